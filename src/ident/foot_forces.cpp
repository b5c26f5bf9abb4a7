#include "ident/foot_forces.hpp"

#include <Eigen/LU>
#include <cmath>

#include "common/error.hpp"

namespace pinnpc::ident {

void FootForceSettings::validate() const {
  if (!std::isfinite(min_abs_det) || min_abs_det < 0.0)
    throw InputError("", "identification.min_abs_det",
                     "expected a finite value ≥ 0 m², got " + std::to_string(min_abs_det));
}

Vec3 FootForces::sum() const noexcept {
  Vec3 s = Vec3::Zero();
  for (const Vec3& f : F_W) s += f;
  return s;
}

void estimate_foot_forces(const RobotMeasurement& m, const FootForceSettings& s, FootForces& out) noexcept {
  for (int l = 0; l < kNumLegs; ++l) {
    out.F_W[l].setZero();
    out.counted[l] = false;
    if (s.use_contact && !m.contact[l]) continue;
    const Mat3& J = m.J_F[l];
    const double det = J.determinant();
    if (!(std::abs(det) >= s.min_abs_det)) continue;
    Vec3 rhs = -m.tau.segment<3>(kJointsPerLeg * l);
    if (s.gravity_compensation) rhs += m.tau_gravity.segment<3>(kJointsPerLeg * l);
    // F = J⁻ᵀ rhs: solve Jᵀ F = rhs.
    out.F_W[l] = J.transpose().inverse() * rhs;
    out.counted[l] = true;
  }
}

}  // namespace pinnpc::ident
