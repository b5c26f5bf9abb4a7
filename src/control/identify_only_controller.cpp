#include "control/identify_only_controller.hpp"

namespace pinnpc::control {

namespace {

IdentifyThenTrotSettings identify_only(const OpiStandSettings& s) {
  IdentifyThenTrotSettings p;
  p.knowledge = PayloadKnowledge::identified;
  p.identify = true;
  p.identification = s;
  p.identification.ident.continuous = false;
  return p;
}

}  // namespace

IdentifyOnlyController::IdentifyOnlyController(const RobotDescription& robot, const OpiStandSettings& settings)
    : phase_(robot, identify_only(settings)) {}

void IdentifyOnlyController::step(const RobotMeasurement& m, Vec12& tau) noexcept { phase_.step(m, tau, scratch_); }

}  // namespace pinnpc::control
