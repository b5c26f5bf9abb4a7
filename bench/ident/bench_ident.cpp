// Per-tick cost of the payload identification and of the acql controller, on measurements
// recorded from the simulator (the controller's share only; the simulator is not timed).
#include <benchmark/benchmark.h>

#include <vector>

#include "control/acql_controller.hpp"
#include "control/opi_stand_controller.hpp"
#include "ident/payload_identifier.hpp"
#include "sim/simulator.hpp"

namespace {

using namespace pinnpc;

const std::string kModel = std::string(PINNPC_SOURCE_DIR) + "/models/kirin/kirin.xml";

// Measurements of `seconds` of closed-loop control by `c` with a 50 kg payload.
std::vector<RobotMeasurement> record(control::Controller& c, sim::Simulator& s, double seconds) {
  s.reset_standing(2.95);
  s.set_payload(sim::PayloadSpec{50.0, Vec3(0.05, 0.0, 0.0), {}});
  c.reset(s.measure());
  std::vector<RobotMeasurement> ms;
  Vec12 tau;
  for (int k = 0; k < static_cast<int>(seconds / s.timestep()); ++k) {
    ms.push_back(s.measure());
    c.step(ms.back(), tau);
    s.step(tau);
  }
  return ms;
}

// ident::PayloadIdentifier::update (continuous, so every call does the full update).
void BM_PayloadIdentifierUpdate(benchmark::State& state) {
  sim::Simulator s(kModel);
  control::OpiStandController c(s.description());
  const std::vector<RobotMeasurement> ms = record(c, s, 1.0);
  ident::IdentificationSettings st;
  st.continuous = true;
  ident::PayloadIdentifier id(s.description(), st);
  id.reset(ms.front());
  std::size_t i = 0;
  for (auto _ : state) {
    id.update(ms[i]);
    benchmark::DoNotOptimize(id.payload_mass());
    if (++i == ms.size()) {
      state.PauseTiming();
      i = 0;
      id.reset(ms.front());
      state.ResumeTiming();
    }
  }
}
BENCHMARK(BM_PayloadIdentifierUpdate);

// AcqlController::step while trotting: state estimate, gait and swing planning, the wrench
// PID, the stance-force QP (every tick) and the leg torques.
void BM_AcqlTrotStep(benchmark::State& state) {
  sim::Simulator s(kModel);
  control::AcqlSettings st;
  st.payload.identify = false;
  control::AcqlController c(s.description(), st);
  const std::vector<RobotMeasurement> ms = record(c, s, 2.0);
  c.reset(ms.front());
  Vec12 tau;
  std::size_t i = 0;
  for (auto _ : state) {
    c.step(ms[i], tau);
    benchmark::DoNotOptimize(tau.data());
    if (++i == ms.size()) {
      state.PauseTiming();
      i = 0;
      c.reset(ms.front());
      state.ResumeTiming();
    }
  }
  state.counters["qp_iterations"] = c.force_qp().solver().result().iterations;
}
BENCHMARK(BM_AcqlTrotStep)->MinTime(1.0);

}  // namespace

BENCHMARK_MAIN();
