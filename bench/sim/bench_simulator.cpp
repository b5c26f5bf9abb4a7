// Simulation speed: one 1 kHz tick = measure + (controller) + step. The counter
// `realtime_factor` is simulated seconds per second of CPU time of this single thread.
#include <benchmark/benchmark.h>

#include "control/stand_controller.hpp"
#include "sim/simulator.hpp"

namespace {

using namespace pinnpc;

const std::string kModel = std::string(PINNPC_SOURCE_DIR) + "/models/kirin/kirin.xml";

// Standing with the stand controller and a payload of state.range(0) kg.
void BM_StandTick(benchmark::State& state) {
  sim::Simulator s(kModel);
  s.set_payload(sim::PayloadSpec{static_cast<double>(state.range(0)), Vec3::Zero(), {}});
  s.reset_standing(0.0);
  control::StandController c(s.description());
  c.reset(s.measure());
  Vec12 tau;
  for (auto _ : state) {
    const RobotMeasurement& m = s.measure();
    c.step(m, tau);
    s.step(tau);
    benchmark::DoNotOptimize(tau.data());
  }
  state.counters["realtime_factor"] =
      benchmark::Counter(s.timestep() * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_StandTick)->Arg(0)->Arg(100)->Arg(225)->MinTime(2.0);

// The controller's share of a tick: StandController::step on a fixed standing measurement.
void BM_StandControllerStep(benchmark::State& state) {
  sim::Simulator s(kModel);
  s.reset_standing(0.0);
  control::StandController c(s.description());
  const RobotMeasurement m = s.measure();
  c.reset(m);
  Vec12 tau;
  for (auto _ : state) {
    c.step(m, tau);
    benchmark::DoNotOptimize(tau.data());
  }
}
BENCHMARK(BM_StandControllerStep);

}  // namespace

BENCHMARK_MAIN();
