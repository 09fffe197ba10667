// Google Benchmark: the core's hot paths (placeholder until all modules land).
#include <benchmark/benchmark.h>

#include "omni_core/kinematics.hpp"
#include "omni_core/presets.hpp"

static void BM_InverseKinematics(benchmark::State& state) {
  const omni::OmniKinematics<4> kin(omni::presets::paperXBase(0.05, 0.24));
  omni::Twist2 t{0.3, -0.2, 0.5};
  for (auto _ : state) {
    benchmark::DoNotOptimize(t);
    auto w = kin.inverse(t);
    benchmark::DoNotOptimize(w);
  }
}
BENCHMARK(BM_InverseKinematics);

BENCHMARK_MAIN();
