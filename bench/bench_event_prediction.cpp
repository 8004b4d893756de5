// Cost of one prediction of the event-driven bed (ns per call) on states drawn from the default
// scene's measured bed (bench/bed/default_scene/profiles.csv: density and T_z per height above the
// vibrating base): a particle at height Z above the wall with probability ∝ count(Z), vertical
// velocity ⟨v_z⟩ + N(0, 2T_z) U_0², at a uniformly random phase of the wall.
#include <benchmark/benchmark.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bulk/event/prediction.hpp"
#include "common/csv.hpp"

namespace {
using namespace stickslip;
using namespace stickslip::bulk::event;

constexpr double kG = 1.0, kR = 0.5;
const VibratingWall kWall{0.5, 2.26, bulk::WallMotion::sine};  // the default scene: A = 0.5 d, f = 2.26 √(g/d)

struct Bin {
  double z, count, t_z, mean_vz;
};

std::vector<Bin> read_profile() {
  const std::string path = std::string(STICKSLIP_SOURCE_DIR) + "/bench/bed/default_scene/profiles.csv";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::vector<Bin> bins;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {  // Z,count,volume_fraction,T_x,T_y,T_z,...,mean_vz (column 17)
      header = false;
      continue;
    }
    std::vector<double> f;
    for (const std::string& cell : csv::split(line)) f.push_back(cell.empty() ? 0.0 : std::stod(cell));
    if (f.size() > 17 && f[1] > 0) bins.push_back({f[0], f[1], f[5], f[17]});
  }
  return bins;
}

struct State {
  double z, vz, t;
};

std::vector<State> bed_states(std::size_t n) {
  const std::vector<Bin> bins = read_profile();
  std::vector<double> weights;
  for (const Bin& b : bins) weights.push_back(b.count);
  std::mt19937_64 rng(42);
  std::discrete_distribution<std::size_t> pick(weights.begin(), weights.end());
  std::uniform_real_distribution<double> in_bin(-0.25, 0.25), phase(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double u0 = 2.0 * std::numbers::pi * kWall.amplitude * kWall.frequency;
  std::vector<State> out;
  while (out.size() < n) {
    const Bin& b = bins[pick(rng)];
    const double t = (100.0 + phase(rng)) / kWall.frequency;
    const double height = b.z + in_bin(rng);
    if (height <= kR) continue;  // overlapping the wall: not a state of a hard-sphere bed
    const double vz = (b.mean_vz + std::sqrt(2.0 * b.t_z) * normal(rng)) * u0;
    out.push_back({kWall.position(t) + height, vz, t});
  }
  return out;
}

// The same states carried to their wall collision and reflected with e_n = 0.9: what the engine
// predicts from right after each wall collision.
std::vector<State> after_wall_collision(const std::vector<State>& in) {
  std::vector<State> out;
  for (const State& s : in) {
    const WallHit hit = predict_bottom_wall(s.z, s.vz, s.t, kNever, kR, kG, kWall);
    const double tau = hit.time - s.t;
    const double vz = s.vz - kG * tau;
    out.push_back({s.z + tau * (s.vz - 0.5 * kG * tau), hit.wall_velocity - 0.9 * (vz - hit.wall_velocity), hit.time});
  }
  return out;
}

void run_bottom(benchmark::State& state, const std::vector<State>& states) {
  std::size_t i = 0;
  for (auto _ : state) {
    const State& s = states[i];
    benchmark::DoNotOptimize(predict_bottom_wall(s.z, s.vz, s.t, kNever, kR, kG, kWall).time);
    i = i + 1 == states.size() ? 0 : i + 1;
  }
}

void BM_BottomWall_BedStates(benchmark::State& state) {
  static const std::vector<State> states = bed_states(1 << 14);
  run_bottom(state, states);
}

void BM_BottomWall_AfterWallCollision(benchmark::State& state) {
  static const std::vector<State> states = after_wall_collision(bed_states(1 << 14));
  run_bottom(state, states);
}

void BM_TopWall_BedStates(benchmark::State& state) {
  static const std::vector<State> states = bed_states(1 << 14);
  std::size_t i = 0;
  for (auto _ : state) {
    const State& s = states[i];
    benchmark::DoNotOptimize(predict_top_wall(s.z, s.vz, s.t, kR, kG, 30.0));
    i = i + 1 == states.size() ? 0 : i + 1;
  }
}

void BM_Pair(benchmark::State& state) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<std::pair<Vec3, Vec3>> pairs;
  for (int k = 0; k < (1 << 14); ++k) {
    const Vec3 d{n(rng), n(rng), n(rng)};
    pairs.push_back({d * (1.0 + 0.5 / norm(d)), Vec3{n(rng), n(rng), n(rng)}});  // within ~1.5 d
  }
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(predict_pair(pairs[i].first, pairs[i].second, 1.0, 1.0));
    i = i + 1 == pairs.size() ? 0 : i + 1;
  }
}

BENCHMARK(BM_BottomWall_BedStates);
BENCHMARK(BM_BottomWall_AfterWallCollision);
BENCHMARK(BM_TopWall_BedStates);
BENCHMARK(BM_Pair);

}  // namespace

BENCHMARK_MAIN();
