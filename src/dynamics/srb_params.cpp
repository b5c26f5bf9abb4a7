#include "dynamics/srb_params.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>

#include "common/error.hpp"
#include "common/text.hpp"

namespace pinnpc::dynamics {

namespace {

std::string mat(const Mat3& m) {
  std::ostringstream s;
  s.precision(9);
  s << "[";
  for (int r = 0; r < 3; ++r) {
    s << (r ? "; " : "");
    for (int c = 0; c < 3; ++c) s << (c ? ", " : "") << m(r, c);
  }
  s << "]";
  return s.str();
}

}  // namespace

void SrbParams::validate(const std::string& source) const {
  if (!std::isfinite(mass) || mass <= 0.0)
    throw InputError(source, "mass", "expected a finite mass > 0 kg, got " + format_general(mass, 9));
  if (!inertia_B.allFinite())
    throw InputError(source, "inertia_B", "expected finite entries, got " + mat(inertia_B));
  const double scale = inertia_B.cwiseAbs().maxCoeff();
  if ((inertia_B - inertia_B.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale)
    throw InputError(source, "inertia_B", "expected a symmetric matrix, got " + mat(inertia_B));
  const Vec3 moments = Eigen::SelfAdjointEigenSolver<Mat3>(inertia_B, Eigen::EigenvaluesOnly).eigenvalues();
  if (!(moments.minCoeff() > 0.0))
    throw InputError(source, "inertia_B",
                     "expected a positive definite matrix, got smallest principal moment " +
                         format_general(moments.minCoeff(), 9) + " kg·m²");
  // Principal moments of a rigid body satisfy I_a ≤ I_b + I_c (the largest is the one to check).
  if (moments(2) > (moments(0) + moments(1)) * (1.0 + 1e-9))
    throw InputError(source, "inertia_B",
                     "expected principal moments satisfying the triangle inequality, got " +
                         format_general(moments(0), 9) + ", " + format_general(moments(1), 9) + ", " + format_general(moments(2), 9) + " kg·m²");
  if (!com_B.allFinite())
    throw InputError(source, "com_B", "expected finite entries, got a non-finite offset");
  if (!std::isfinite(gravity) || gravity < 0.0)
    throw InputError(source, "gravity", "expected a finite value >= 0 m/s², got " + format_general(gravity, 9));
}

SrbParams srb_params_from_robot(const RobotDescription& robot) {
  SrbParams p;
  p.mass = robot.mass_total;
  p.inertia_B = robot.inertia_B;
  p.com_B = robot.com_B;
  p.validate(robot.model_file.empty() ? "RobotDescription" : robot.model_file);
  return p;
}

const char* to_string(PayloadModel m) { return m == PayloadModel::composite ? "composite" : "paper"; }

bool parse_payload_model(const std::string& name, PayloadModel& out) {
  if (name == "paper") {
    out = PayloadModel::paper;
  } else if (name == "composite") {
    out = PayloadModel::composite;
  } else {
    return false;
  }
  return true;
}

void PayloadPhysics::validate(const std::string& source) const {
  const Mat3& K = inertia_per_kg;
  if (!K.allFinite()) throw InputError(source, "inertia_per_kg", "expected finite entries, got " + mat(K));
  if ((K - K.transpose()).cwiseAbs().maxCoeff() > 1e-12 * (1.0 + K.cwiseAbs().maxCoeff()))
    throw InputError(source, "inertia_per_kg", "expected a symmetric matrix, got " + mat(K));
  const Vec3 k = Eigen::SelfAdjointEigenSolver<Mat3>(K, Eigen::EigenvaluesOnly).eigenvalues();
  if (k.minCoeff() < -1e-12)
    throw InputError(source, "inertia_per_kg",
                     "expected a positive semi-definite matrix, got smallest principal value " + format_general(k.minCoeff(), 9));
  if (k(2) > (k(0) + k(1)) * (1.0 + 1e-9) + 1e-15)
    throw InputError(source, "inertia_per_kg",
                     "expected principal values satisfying the triangle inequality, got " + format_general(k(0), 9) + ", " +
                         format_general(k(1), 9) + ", " + format_general(k(2), 9) + " m²");
}

Mat3 box_inertia_per_kg(const Vec3& s) {
  const Vec3 q = s.cwiseProduct(s);
  return (Vec3(q.y() + q.z(), q.x() + q.z(), q.x() + q.y()) / 12.0).asDiagonal();
}

SrbParams composite_srb_params(const SrbParams& robot, double m_p, const Vec3& r_p_B, const Mat3& I_p_B) {
  if (!(m_p > 0.0)) return robot;
  // S(d) = |d|² I − d dᵀ: the inertia of a unit point mass at d about the origin.
  const auto S = [](const Vec3& d) -> Mat3 { return d.squaredNorm() * Mat3::Identity() - d * d.transpose(); };
  SrbParams c = robot;
  c.mass = robot.mass + m_p;
  c.com_B = (robot.mass * robot.com_B + m_p * r_p_B) / c.mass;
  c.inertia_B = robot.inertia_B + robot.mass * S(robot.com_B - c.com_B) + I_p_B + m_p * S(r_p_B - c.com_B);
  c.inertia_B = 0.5 * (c.inertia_B + c.inertia_B.transpose()).eval();
  return c;
}

}  // namespace pinnpc::dynamics
