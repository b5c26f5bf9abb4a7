#pragma once
// The `stand` controller: holds the standing posture of RobotDescription (base at
// stand_height, level, heading of the reset) with joint PID around q_stand plus gravity
// compensation through each leg's foot Jacobian:
//   τ_leg = Kp (q_stand − q) − Kd q̇ + Ki ∫(q_stand − q) dt − J_Fᵀ F,   F = (m_model g / 4) e_z,
// where J_F is the measured 3×3 world-frame foot Jacobian and m_model is the nominal robot
// mass (mass_model = false) or robot + the payload mass the controller was told (true).
// The integral term removes the steady sag that an unknown payload causes (the feed-forward
// only carries the modelled mass); it is clamped per joint (anti-windup).
#include "common/robot_description.hpp"
#include "control/controller.hpp"

namespace pinnpc::control {

struct StandSettings {
  Vec3 kp{1500.0, 1500.0, 30000.0};       // stiffness per joint type HAA, HFE (N·m/rad), KFE (N/m)
  Vec3 kd{40.0, 40.0, 1000.0};            // damping HAA, HFE (N·m·s/rad), KFE (N·s/m)
  Vec3 ki{500.0, 500.0, 60000.0};         // integral gain HAA, HFE (N·m/(rad·s)), KFE (N/(m·s))
  Vec3 integral_limit{80.0, 80.0, 2500.0};  // max |integral effort| HAA, HFE (N·m), KFE (N)
  // false: feed-forward with the nominal robot mass (payload unknown); true: robot + the
  // payload mass given with set_payload_mass (an oracle for comparisons).
  bool mass_model = false;
  // Throws InputError("", "controller.<field>", "expected …, got …").
  void validate() const;
};

class StandController final : public Controller {
 public:
  // `robot` supplies q_stand, stand_height and the nominal mass. Throws InputError on bad
  // settings.
  explicit StandController(const RobotDescription& robot, const StandSettings& settings = {});

  // Reference: base at (p_xy at reset, stand_height), roll = pitch = 0, yaw at reset; zero
  // velocity. Clears the integral.
  void reset(const RobotMeasurement& m) override;
  void step(const RobotMeasurement& m, Vec12& tau) noexcept override;
  const ControllerTelemetry& telemetry() const override { return telemetry_; }

  // kg, the payload mass used by the feed-forward when settings.mass_model is true (ignored
  // otherwise); ≥ 0, throws InputError("", "payload.mass", …).
  void set_payload_mass(double mass_kg);
  // kg, the mass the feed-forward carries (robot, plus the told payload if mass_model).
  double model_mass() const;
  const StandSettings& settings() const { return settings_; }

 private:
  RobotDescription robot_;
  StandSettings settings_;
  double payload_mass_kg_ = 0.0;
  Vec12 kp_, kd_, ki_, i_limit_;  // per joint, expanded from the per-type settings
  Vec12 integral_ = Vec12::Zero();  // N·m | N, the integral effort
  double t_prev_ = 0.0;             // s, time of the previous step
  bool first_step_ = true;
  ControllerTelemetry telemetry_;
};

}  // namespace pinnpc::control
