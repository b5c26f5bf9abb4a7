#include "qp/settings.hpp"

#include <cmath>
#include <string>

#include "common/error.hpp"
#include "common/text.hpp"

namespace pinnpc::qp {

namespace {

[[noreturn]] void reject(const char* field, const std::string& expected, double got) {
  throw InputError("qp settings", field, "expected " + expected + ", got " + format_general(got, 6));
}

void require_positive(const char* field, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) reject(field, "a finite number > 0", v);
}

void require_nonnegative(const char* field, double v) {
  if (!(v >= 0.0) || !std::isfinite(v)) reject(field, "a finite number ≥ 0", v);
}

}  // namespace

void Settings::validate() const {
  require_positive("rho", rho);
  require_positive("sigma", sigma);
  if (!(alpha > 0.0 && alpha < 2.0)) reject("alpha", "a number in (0, 2)", alpha);
  require_positive("rho_min", rho_min);
  require_positive("rho_max", rho_max);
  if (rho_max < rho_min) reject("rho_max", "≥ rho_min (" + format_general(rho_min, 6) + ")", rho_max);
  if (!(rho_eq_over_rho_ineq >= 1.0) || !std::isfinite(rho_eq_over_rho_ineq))
    reject("rho_eq_over_rho_ineq", "a finite number ≥ 1", rho_eq_over_rho_ineq);
  if (scaling < 0) reject("scaling", "an integer ≥ 0", scaling);
  if (check_termination_from < 0) reject("check_termination_from", "an integer ≥ 0", check_termination_from);
  if (equilibrate_interval < 1) reject("equilibrate_interval", "an integer ≥ 1", equilibrate_interval);
  if (adaptive_rho_interval < 1) reject("adaptive_rho_interval", "an integer ≥ 1", adaptive_rho_interval);
  if (!(adaptive_rho_tolerance >= 1.0) || !std::isfinite(adaptive_rho_tolerance))
    reject("adaptive_rho_tolerance", "a finite number ≥ 1", adaptive_rho_tolerance);
  if (max_iter < 1) reject("max_iter", "an integer ≥ 1", max_iter);
  require_nonnegative("eps_abs", eps_abs);
  require_nonnegative("eps_rel", eps_rel);
  if (eps_abs == 0.0 && eps_rel == 0.0) reject("eps_abs", "eps_abs or eps_rel > 0", eps_abs);
  require_positive("eps_prim_inf", eps_prim_inf);
  require_positive("eps_dual_inf", eps_dual_inf);
  if (check_termination < 0) reject("check_termination", "an integer ≥ 0", check_termination);
  require_positive("delta", delta);
  if (polish_refine_iter < 0) reject("polish_refine_iter", "an integer ≥ 0", polish_refine_iter);
  require_nonnegative("time_limit", time_limit);
}

std::string_view status_name(Status s) {
  switch (s) {
    case Status::unsolved: return "unsolved";
    case Status::solved: return "solved";
    case Status::solved_inaccurate: return "solved_inaccurate";
    case Status::primal_infeasible: return "primal_infeasible";
    case Status::primal_infeasible_inaccurate: return "primal_infeasible_inaccurate";
    case Status::dual_infeasible: return "dual_infeasible";
    case Status::dual_infeasible_inaccurate: return "dual_infeasible_inaccurate";
    case Status::max_iterations: return "max_iterations";
    case Status::time_limit: return "time_limit";
    case Status::non_convex: return "non_convex";
  }
  return "unknown";
}

std::string_view update_status_name(UpdateStatus s) {
  switch (s) {
    case UpdateStatus::ok: return "ok";
    case UpdateStatus::not_set_up: return "not_set_up";
    case UpdateStatus::dimension_mismatch: return "dimension_mismatch";
    case UpdateStatus::pattern_mismatch: return "pattern_mismatch";
    case UpdateStatus::invalid_bounds: return "invalid_bounds";
    case UpdateStatus::non_finite: return "non_finite";
  }
  return "unknown";
}

}  // namespace pinnpc::qp
