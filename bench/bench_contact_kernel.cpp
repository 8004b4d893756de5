// Cost of one LSD contact evaluation (contact/lsd_law.hpp) for each composition of the law.
//
//   single/<variant>      one evaluate() per benchmark iteration, cycling through 1024 prepared
//                         contacts (L1/L2-resident): the arithmetic cost of the law.
//   batch_aos/<variant>   all 10^5 contacts of a realistic list per iteration, array of structs
//   batch_soa/<variant>   the same list as a struct of arrays (one array per component)
//   batch_soa_simd/<variant> the SoA loop with __restrict arrays and -fno-math-errno, in its own
//                         translation unit (bench/soa_simd_kernel.cpp) so that the compiler may
//                         evaluate two (SSE2) or more contacts per instruction
//   batch_sorted/<variant> the AoS list reordered so that all sticking contacts come first: the
//                         same work with a predictable stick/slide branch (an experiment: it
//                         measures what the unpredictable branch costs, it is not a layout to use)
//
// The counter `per_contact` is seconds per contact evaluation. The contact list: overlaps
// log-uniform in 1e-5..1e-4 d, velocities O(1), spins O(2/d), tangential histories from zero to
// twice the Coulomb cap, so about half of the frictional contacts stick and half slide.
// Each evaluation reads its history from the prepared list and writes the updated one elsewhere,
// so every iteration sees the same stick/slide mix (evaluating in place would drive every
// contact onto the cap). Both layouts call the same LsdLaw<...>::evaluate: there is one law.
//
// Run (RESULTS.md):  bench_contact_kernel --benchmark_min_time=0.2 --benchmark_repetitions=5
//                    --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <random>
#include <string>
#include <vector>

#include "bench/contact_soa.hpp"
#include "contact/lsd_law.hpp"
#include "contact/lsd_parameters.hpp"

namespace {
using namespace stickslip;
using namespace stickslip::contact;
using bench::ContactListSoa;
using bench::OutputSoa;

// One prepared contact: the evaluator's input and the history before this step.
struct ContactRecord {
  ContactState state;
  Vec3 history;
};

// What a pair loop keeps of one evaluation (the force on j is −force_on_i).
struct ContactOutput {
  Vec3 force_on_i, torque_on_i, torque_on_j;
};

struct ContactList {
  ContactCoefficients coefficients;
  double dt = 0.0;
  std::vector<ContactRecord> records;
  int sliding = 0;  // of the records, how many engage the Coulomb cap (for the report)
};

// A scene: the parameter set, the contact kind, and a name for the report.
struct Variant {
  std::string name;
  LsdParameters parameters;
  ContactKind kind;
};

LsdParameters scene(double mu, double gamma_t_ratio, EndRule rule) {
  LsdParameters p;  // defaults: k_n = 1e8, κ = 2/7, e_n = 0.95, m = d = 1
  p.kappa = 0.75;
  p.e_n = 0.85;
  p.mu = mu;
  p.gamma_t_ratio = gamma_t_ratio;
  p.end_rule = rule;
  validate(p);
  return p;
}

std::vector<Variant> variants() {
  return {
      {"frictionless/overlap/pair", scene(0.0, 0.0, EndRule::overlap), ContactKind::pair},
      {"frictionless/force/pair", scene(0.0, 0.0, EndRule::force), ContactKind::pair},
      {"cap/overlap/pair", scene(0.5, 0.0, EndRule::overlap), ContactKind::pair},
      {"cap/force/pair", scene(0.5, 0.0, EndRule::force), ContactKind::pair},
      {"damped/overlap/pair", scene(0.5, 0.5, EndRule::overlap), ContactKind::pair},
      {"damped/force/pair", scene(0.5, 0.5, EndRule::force), ContactKind::pair},
      {"cap/overlap/wall", scene(0.5, 0.0, EndRule::overlap), ContactKind::wall},
      {"damped/overlap/wall", scene(0.5, 0.5, EndRule::overlap), ContactKind::wall},
  };
}

Vec3 gaussian(std::mt19937_64& rng, double sigma) {
  std::normal_distribution<double> g(0.0, sigma);
  return {g(rng), g(rng), g(rng)};
}

ContactList make_contacts(const Variant& v, std::size_t count, std::uint64_t seed) {
  const LsdParameters& p = v.parameters;
  ContactList list;
  list.coefficients = coefficients(p, v.kind);
  const ContactCoefficients& c = list.coefficients;
  list.dt = timescales(p, v.kind).contact_duration(p.end_rule) / 50.0;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  list.records.resize(count);
  for (ContactRecord& r : list.records) {
    Vec3 n = gaussian(rng, 1.0);
    n = n / norm(n);
    r.state.normal = n;
    r.state.overlap = p.diameter * std::pow(10.0, -5.0 + u(rng));
    r.state.relative_velocity = gaussian(rng, 1.0);
    r.state.omega_i = gaussian(rng, 2.0 / p.diameter);
    r.state.omega_j = v.kind == ContactKind::pair ? gaussian(rng, 2.0 / p.diameter) : Vec3{};
    Vec3 t = gaussian(rng, 1.0);
    t -= dot(t, n) * n;
    // Spring stretch from zero to twice the stretch at the cap of the elastic normal force.
    const double mu = p.mu > 0.0 ? p.mu : 0.5;
    const double stretch_at_cap = mu * c.k_n * r.state.overlap / c.k_t;
    r.history = (2.0 * u(rng) * stretch_at_cap / norm(t)) * t;
  }
  if (p.mu > 0.0) {
    with_lsd_law(p, [&](auto law) {
      using Law = decltype(law);
      for (const ContactRecord& r : list.records) {
        Vec3 h = r.history;
        list.sliding += Law::evaluate(c, r.state, h, list.dt).sliding ? 1 : 0;
      }
    });
  }
  return list;
}

// The same list as a struct of arrays.
ContactListSoa to_soa(const ContactList& l) {
  ContactListSoa soa;
  for (const ContactRecord& r : l.records) {
    const ContactState& s = r.state;
    soa.nx.push_back(s.normal.x), soa.ny.push_back(s.normal.y), soa.nz.push_back(s.normal.z);
    soa.overlap.push_back(s.overlap);
    soa.vx.push_back(s.relative_velocity.x), soa.vy.push_back(s.relative_velocity.y);
    soa.vz.push_back(s.relative_velocity.z);
    soa.wix.push_back(s.omega_i.x), soa.wiy.push_back(s.omega_i.y), soa.wiz.push_back(s.omega_i.z);
    soa.wjx.push_back(s.omega_j.x), soa.wjy.push_back(s.omega_j.y), soa.wjz.push_back(s.omega_j.z);
    soa.hx.push_back(r.history.x), soa.hy.push_back(r.history.y), soa.hz.push_back(r.history.z);
  }
  return soa;
}

// The batched kernels are out of line so that callgrind can attribute instructions to them.
template <class Law>
__attribute__((noinline)) void evaluate_batch_aos(const ContactList& l, ContactOutput* out, Vec3* history_out) {
  const ContactCoefficients c = l.coefficients;
  const double dt = l.dt;
  const std::size_t n = l.records.size();
  const ContactRecord* in = l.records.data();
  for (std::size_t k = 0; k < n; ++k) {
    Vec3 history = in[k].history;
    const ContactForce f = Law::evaluate(c, in[k].state, history, dt);
    out[k] = {f.force_on_i, f.torque_on_i, f.torque_on_j};
    history_out[k] = history;
  }
}

template <class Law>
__attribute__((noinline)) void evaluate_batch_soa(const ContactCoefficients& coefficients, double dt,
                                                  const ContactListSoa& in, OutputSoa& out) {
  const ContactCoefficients c = coefficients;
  const std::size_t n = in.nx.size();
  for (std::size_t k = 0; k < n; ++k) {
    const ContactState s{{in.nx[k], in.ny[k], in.nz[k]},
                         in.overlap[k],
                         {in.vx[k], in.vy[k], in.vz[k]},
                         {in.wix[k], in.wiy[k], in.wiz[k]},
                         {in.wjx[k], in.wjy[k], in.wjz[k]}};
    Vec3 history{in.hx[k], in.hy[k], in.hz[k]};
    const ContactForce f = Law::evaluate(c, s, history, dt);
    out.fx[k] = f.force_on_i.x, out.fy[k] = f.force_on_i.y, out.fz[k] = f.force_on_i.z;
    out.tix[k] = f.torque_on_i.x, out.tiy[k] = f.torque_on_i.y, out.tiz[k] = f.torque_on_i.z;
    out.tjx[k] = f.torque_on_j.x, out.tjy[k] = f.torque_on_j.y, out.tjz[k] = f.torque_on_j.z;
    out.hx[k] = history.x, out.hy[k] = history.y, out.hz[k] = history.z;
  }
}

constexpr std::size_t kSingleCount = 1024;  // power of two: the index wraps with a mask
constexpr std::size_t kBatchCount = 100000;

void set_counters(benchmark::State& state, std::size_t per_iteration, const ContactList& l) {
  state.counters["per_contact"] = benchmark::Counter(
      double(per_iteration), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["sliding"] = double(l.sliding) / double(l.records.size());
}

template <class Law>
void single(benchmark::State& state, const Variant& v) {
  const ContactList l = make_contacts(v, kSingleCount, 7);
  const ContactCoefficients c = l.coefficients;
  std::size_t k = 0;
  for (auto _ : state) {
    k = (k + 1) & (kSingleCount - 1);
    Vec3 history = l.records[k].history;
    ContactForce f = Law::evaluate(c, l.records[k].state, history, l.dt);
    benchmark::DoNotOptimize(f);
    benchmark::DoNotOptimize(history);
  }
  set_counters(state, 1, l);
}

// Times the AoS batch kernel over the list l (shared by batch_aos and batch_sorted).
template <class Law>
void time_batch_aos(benchmark::State& state, const ContactList& l) {
  std::vector<ContactOutput> out(l.records.size());
  std::vector<Vec3> history_out(l.records.size());
  for (auto _ : state) {
    evaluate_batch_aos<Law>(l, out.data(), history_out.data());
    benchmark::DoNotOptimize(out.data());
    benchmark::DoNotOptimize(history_out.data());
    benchmark::ClobberMemory();
  }
  set_counters(state, l.records.size(), l);
}

template <class Law>
void batch_aos(benchmark::State& state, const Variant& v) {
  time_batch_aos<Law>(state, make_contacts(v, kBatchCount, 11));
}

template <class Law>
void batch_sorted(benchmark::State& state, const Variant& v) {
  ContactList l = make_contacts(v, kBatchCount, 11);
  if constexpr (Law::friction) {
    std::stable_partition(l.records.begin(), l.records.end(), [&](const ContactRecord& r) {
      Vec3 h = r.history;
      return !Law::evaluate(l.coefficients, r.state, h, l.dt).sliding;
    });
  }
  time_batch_aos<Law>(state, l);
}

template <class Law>
void batch_soa_simd(benchmark::State& state, const Variant& v) {
  const ContactList l = make_contacts(v, kBatchCount, 11);
  const ContactListSoa in = to_soa(l);
  OutputSoa out(l.records.size());
  for (auto _ : state) {
    bench::evaluate_batch_soa_simd<Law>(l.coefficients, l.dt, in, out);
    benchmark::DoNotOptimize(out.fx.data());
    benchmark::DoNotOptimize(out.hx.data());
    benchmark::ClobberMemory();
  }
  set_counters(state, l.records.size(), l);
  // The vectorised loop must compute exactly what the scalar one does (same operations, same
  // order; no -ffast-math): compare with the AoS kernel bit for bit.
  std::vector<ContactOutput> reference(l.records.size());
  std::vector<Vec3> reference_history(l.records.size());
  evaluate_batch_aos<Law>(l, reference.data(), reference_history.data());
  for (std::size_t k = 0; k < l.records.size(); ++k) {
    const ContactOutput& r = reference[k];
    const Vec3& h = reference_history[k];
    if (r.force_on_i.x != out.fx[k] || r.force_on_i.y != out.fy[k] || r.force_on_i.z != out.fz[k] ||
        r.torque_on_i.x != out.tix[k] || r.torque_on_i.y != out.tiy[k] || r.torque_on_i.z != out.tiz[k] ||
        r.torque_on_j.x != out.tjx[k] || r.torque_on_j.y != out.tjy[k] || r.torque_on_j.z != out.tjz[k] ||
        h.x != out.hx[k] || h.y != out.hy[k] || h.z != out.hz[k]) {
      state.SkipWithError(("SoA simd result differs from AoS at contact " + std::to_string(k)).c_str());
      return;
    }
  }
}

template <class Law>
void batch_soa(benchmark::State& state, const Variant& v) {
  const ContactList l = make_contacts(v, kBatchCount, 11);
  const ContactListSoa in = to_soa(l);
  OutputSoa out(l.records.size());
  for (auto _ : state) {
    evaluate_batch_soa<Law>(l.coefficients, l.dt, in, out);
    benchmark::DoNotOptimize(out.fx.data());
    benchmark::DoNotOptimize(out.hx.data());
    benchmark::ClobberMemory();
  }
  set_counters(state, l.records.size(), l);
}

}  // namespace

int main(int argc, char** argv) {
  // The law is composed from the scene once, as the impact solver and the bed do (with_lsd_law).
  for (const Variant& v : variants()) {
    with_lsd_law(v.parameters, [&](auto law) {
      using Law = decltype(law);
      benchmark::RegisterBenchmark(("single/" + v.name).c_str(), single<Law>, v);
      benchmark::RegisterBenchmark(("batch_aos/" + v.name).c_str(), batch_aos<Law>, v)->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark(("batch_soa/" + v.name).c_str(), batch_soa<Law>, v)->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark(("batch_soa_simd/" + v.name).c_str(), batch_soa_simd<Law>, v)
          ->Unit(benchmark::kMicrosecond);
      if constexpr (Law::friction)
        benchmark::RegisterBenchmark(("batch_sorted/" + v.name).c_str(), batch_sorted<Law>, v)
            ->Unit(benchmark::kMicrosecond);
    });
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
