// Cost of one impact per integrator (µs): the price of each row of a table.
#include <benchmark/benchmark.h>

#include <cmath>

#include "collision/solver/impact.hpp"

namespace {
using namespace stickslip::collision;

ImpactSetup hard_case(double angle) {
  ImpactSetup s;
  s.law.kappa = 0.75;
  s.law.mu = 0.5;
  s.law.e_n = 0.95;
  s.angle_deg = angle;
  return s;
}

void run(benchmark::State& state, IntegratorSettings settings) {
  double angle = 1.0;
  for (auto _ : state) {
    const auto r = solve_impact(hard_case(angle), settings);
    benchmark::DoNotOptimize(r.beta);
    angle = angle < 88.0 ? angle + 1.0 : 1.0;  // sweep γ: every regime is visited
  }
}

void BM_Reference(benchmark::State& state) { run(state, IntegratorSettings{}); }
void BM_Verlet(benchmark::State& state) {
  IntegratorSettings s;
  s.integrator = Integrator::verlet;
  s.steps_per_tc = static_cast<double>(state.range(0));
  run(state, s);
}
void BM_CvodeBdf(benchmark::State& state) {
  IntegratorSettings s;
  s.integrator = Integrator::cvode_bdf;
  s.rtol = std::pow(10.0, -static_cast<double>(state.range(0)));
  run(state, s);
}
void BM_CvodeAdams(benchmark::State& state) {
  IntegratorSettings s;
  s.integrator = Integrator::cvode_adams;
  s.rtol = std::pow(10.0, -static_cast<double>(state.range(0)));
  run(state, s);
}

BENCHMARK(BM_Reference)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Verlet)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CvodeBdf)->Arg(6)->Arg(10)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CvodeAdams)->Arg(6)->Arg(10)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
