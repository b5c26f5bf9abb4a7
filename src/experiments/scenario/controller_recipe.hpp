#pragma once
// One controller's settings while make_controller resolves them (controller_registry.hpp's
// resolution order), and its build. Each registry entry creates its recipe with the settings
// it starts from (tuned defaults or the recording settings); make_controller fills the parts
// every trotting controller shares (payload phase, gait, locomotion fit, estimator, reference)
// through the accessors, asks the recipe for its own parts (fit, options, gain multipliers) and
// builds. Internal to experiments (the factory and the registry).
#include <memory>

#include "common/robot_description.hpp"
#include "control/controller.hpp"
#include "control/gain_multipliers.hpp"
#include "control/identify_then_trot.hpp"
#include "control/locomotion_assembly.hpp"
#include "control/robot_scale.hpp"
#include "experiments/scenario/controller_registry.hpp"
#include "locomotion/reference_trajectory.hpp"
#include "mpc/settings.hpp"
#include "sim/simulator.hpp"

namespace pinnpc::experiments {

struct Scenario;

class ControllerRecipe {
 public:
  virtual ~ControllerRecipe() = default;
  // The shared parts of the settings; nullptr where the controller has none (stand: no
  // locomotion; stand and l1-mpc: no identify-then-trot payload phase).
  virtual control::LocomotionAssemblySettings* locomotion() noexcept { return nullptr; }
  virtual locomotion::ReferenceSettings* reference() noexcept { return nullptr; }
  virtual control::IdentifyThenTrotSettings* payload() noexcept { return nullptr; }
  virtual mpc::MpcSettings* mpc() noexcept { return nullptr; }  // the MPC's settings (none: nullptr)
  // Its own parts (MPC, PID, force QP, stand gains) fitted to the robot.
  virtual void fit(const control::RobotScale& k) noexcept = 0;
  // Its own scenario options (`c`), as given: after the fit, in the robot's units.
  virtual void configure(const ControllerConfig& c) { (void)c; }
  // The friction coefficient its friction pyramids assume (the MPC's and the force QP's mu).
  virtual void set_friction(double mu) noexcept { (void)mu; }
  // The multipliers of the gains it takes (ControllerEntry::gains; 1 keeps a gain).
  virtual void scale(const control::GainMultipliers& g) noexcept { (void)g; }
  // The controller of the resolved settings; `oracle`: the simulator's payload, handed over
  // only with mass_model true (nullptr otherwise). Throws InputError(sc.file, "controller…", …)
  // for options the settings do not fit (e.g. a PINN of another robot).
  virtual std::unique_ptr<control::Controller> build(const Scenario& sc, const RobotDescription& robot,
                                                     const sim::PayloadSpec* oracle) = 0;
};

// The scenario's payload knowledge as the controllers take it.
control::PayloadKnowledge knowledge_of(MassModel m) noexcept;

}  // namespace pinnpc::experiments
