// Speed of the reduced model (a benchmark, not a test): one operating point, a 100-point
// speed-force curve, a resonance continuation, on the reference scene with N = 16.
#include <usm/reduced/studies.hpp>

#include <benchmark/benchmark.h>

namespace
{
usm::Scene scene() { return usm::load_scene(std::string(USM_SCENE_DIR) + "/reference.json"); }

void operating_point(benchmark::State &state)
{
  const usm::Scene s = scene();
  for (auto _ : state)
  {
    const auto r = usm::reduced::solve_operating_point(s, 16, -0.3);
    benchmark::DoNotOptimize(r.tangential.motor_force);
  }
}
BENCHMARK(operating_point)->Unit(benchmark::kMillisecond);

void tangential_only(benchmark::State &state)
{
  const usm::Scene s = scene();
  const usm::reduced::NormalContactModel m(s, 16);
  const auto n = m.solve();
  for (auto _ : state)
    benchmark::DoNotOptimize(usm::reduced::TangentialContactModel(m, n, -0.3).solve().motor_force);
}
BENCHMARK(tangential_only)->Unit(benchmark::kMillisecond);

void speed_force_100(benchmark::State &state)
{
  const usm::Scene s = scene();
  for (auto _ : state)
    benchmark::DoNotOptimize(usm::reduced::speed_force_curve(s, 16, 100, 1.2).no_load_speed_m_s);
}
BENCHMARK(speed_force_100)->Unit(benchmark::kMillisecond);

void resonance_continuation(benchmark::State &state)
{
  const usm::Scene s = scene();
  int steps = 0;
  for (auto _ : state)
  {
    const auto c = usm::reduced::resonance_curve(s, 16, 38000, 52000, 400, 0.02, false);
    steps = c.steps;
    benchmark::DoNotOptimize(c.sweep_up_jump_hz);
  }
  state.counters["steps"] = steps;
}
BENCHMARK(resonance_continuation)->Unit(benchmark::kMillisecond);
} // namespace

BENCHMARK_MAIN();
