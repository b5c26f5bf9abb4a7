#include "mpc/settings.hpp"

#include <cmath>
#include <string>

#include "common/error.hpp"
#include "common/text.hpp"

namespace pinnpc::mpc {

namespace {

constexpr const char* kSource = "mpc settings";

const SettingCheck require{kSource, "", 9};


std::string indexed(const char* field, int i) { return std::string(field) + "[" + std::to_string(i) + "]"; }

}  // namespace

std::string_view qp_backend_name(QpBackend b) { return b == QpBackend::condensed ? "condensed" : "sparse"; }

bool parse_qp_backend(std::string_view name, QpBackend& out) {
  if (name == "sparse") out = QpBackend::sparse;
  else if (name == "condensed") out = QpBackend::condensed;
  else return false;
  return true;
}

qp::Settings default_mpc_qp_settings() {
  qp::Settings s;
  s.scaling = 4;
  s.eps_abs = 1e-3;
  s.eps_rel = 1e-3;
  s.check_termination = 5;
  s.check_termination_from = 15;
  s.max_iter = 400;
  s.adaptive_rho_interval = 25;
  s.equilibrate_interval = 10;
  s.warm_start = true;
  s.polish = false;
  return s;
}

void MpcSettings::validate() const {
  require(horizon >= 1 && horizon <= kMaxHorizon, "horizon", "an integer in [1, " + std::to_string(kMaxHorizon) + "]",
          horizon);
  require(std::isfinite(dt) && dt > 0.0, "dt", "a step > 0 s", dt);
  for (int i = 0; i < 12; ++i)
    require(std::isfinite(q_weights[i]) && q_weights[i] >= 0.0, indexed("q_weights", i), "a finite weight >= 0",
            q_weights[i]);
  for (int i = 0; i < 3; ++i) {
    require(std::isfinite(r_weights[i]) && r_weights[i] >= 0.0, indexed("r_weights", i), "a finite weight >= 0",
            r_weights[i]);
    require(!std::isnan(du_max[i]) && du_max[i] > 0.0, indexed("du_max", i), "a bound > 0 N (may be inf)",
            du_max[i]);
  }
  require(std::isfinite(u_regularization) && u_regularization >= 0.0, "u_regularization", "a finite weight >= 0",
          u_regularization);
  require(std::isfinite(step_weight) && step_weight >= 0.0, "step_weight", "a finite weight >= 0", step_weight);
  require(std::isfinite(mu) && mu > 0.0 && mu <= 2.0, "mu", "a friction coefficient in (0, 2]", mu);
  require(std::isfinite(fz_min) && fz_min >= 0.0, "fz_min", "a force >= 0 N", fz_min);
  require(std::isfinite(fz_max) && fz_max > fz_min, "fz_max", "a finite force > fz_min (" + format_general(fz_min, 9) + " N)",
          fz_max);
  require(effort_steps >= 0 && effort_steps <= kMaxHorizon, "effort_steps",
          "an integer in [0, " + std::to_string(kMaxHorizon) + "]", effort_steps);
  require(std::isfinite(effort_margin) && effort_margin >= 0.0 && effort_margin < 1.0, "effort_margin",
          "a share in [0, 1)", effort_margin);
  // Δu is eliminated: the cost must still be strictly convex in u (R > 0 or α > 0).
  require(u_regularization > 0.0 || r_weights.minCoeff() > 0.0, "r_weights",
          "weights > 0 when u_regularization is 0 (the cost must be strictly convex in u)", r_weights.minCoeff());
  require(condensed_admm_iterations >= 1, "condensed_admm_iterations", "an integer >= 1", condensed_admm_iterations);
  require(condensed_ipm_iterations >= 0 && condensed_ipm_iterations <= 1000, "condensed_ipm_iterations",
          "an integer in [0, 1000]", condensed_ipm_iterations);
  require(condensed_active_set_iterations >= 0 && condensed_active_set_iterations <= 100000,
          "condensed_active_set_iterations", "an integer in [0, 100000]", condensed_active_set_iterations);
  if (state_bounds && qp_backend == QpBackend::condensed)
    throw InputError(kSource, "qp_backend", "expected sparse with state_bounds (the condensed QP has no state rows), got condensed");
  if (state_bounds) {
    for (int i = 0; i < 12; ++i) {
      require(!std::isnan(x_min[i]), indexed("x_min", i), "a bound (may be -inf)", x_min[i]);
      require(!std::isnan(x_max[i]) && x_max[i] >= x_min[i], indexed("x_max", i),
              "a bound >= x_min (" + format_general(x_min[i], 9) + ")", x_max[i]);
    }
  }
  qp.validate();
}

MpcSettings default_controller_mpc_settings() {
  MpcSettings s;
  s.qp_backend = QpBackend::condensed;
  s.condensed_active_set_iterations = kDefaultActiveSetIterations;
  return s;
}

}  // namespace pinnpc::mpc
