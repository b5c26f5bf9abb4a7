#pragma once
// The identification phase alone (`pinnpc identify`, datagen's episodes; docs/ident.md): the
// payload phase every identifying controller composes (control::IdentifyThenTrot, identified,
// the OPI phase on) with no trot after it. The robot stands under the OPI stand controller until
// the estimate settles or max_time; done() then, and payload() is what a trot would be handed. Identification continuous is off (the run ends at the hand-over).
#include "common/robot_description.hpp"
#include "common/robot_measurement.hpp"
#include "control/controller.hpp"
#include "control/identify_then_trot.hpp"
#include "control/opi_stand_controller.hpp"

namespace pinnpc::control {

class IdentifyOnlyController final : public Controller {
 public:
  // Validates (throws InputError).
  IdentifyOnlyController(const RobotDescription& robot, const OpiStandSettings& settings);

  void reset(const RobotMeasurement& m) override { phase_.reset(m); }
  // The OPI stand controller's efforts until the hand-over (that tick included); nothing after.
  void step(const RobotMeasurement& m, Vec12& tau) noexcept override;
  // The OPI stand controller's report (its estimate as it runs).
  const ControllerTelemetry& telemetry() const override { return phase_.identification_telemetry(); }
  bool identifies_payload() const override { return true; }

  // The phase handed over (the estimate settled or max_time).
  bool done() const noexcept { return phase_.trotting(); }
  const ident::PayloadIdentifier& identifier() const { return phase_.identifier(); }
  // The payload handed over (valid once done()).
  const dynamics::PayloadEstimate& payload() const noexcept { return phase_.payload(); }

 private:
  IdentifyThenTrot phase_;
  ControllerTelemetry scratch_;  // step()'s telemetry target (telemetry() reads the phase's own)
};

}  // namespace pinnpc::control
