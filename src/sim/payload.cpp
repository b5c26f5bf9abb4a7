#include "sim/simulator_impl.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace pinnpc::sim {

Vec3 default_payload_box_size() { return {0.4, 0.3, 0.2}; }

Mat3 solid_box_inertia(double mass_kg, const Vec3& s) {
  const double k = mass_kg / 12.0;
  return Vec3(k * (s.y() * s.y() + s.z() * s.z()), k * (s.x() * s.x() + s.z() * s.z()),
              k * (s.x() * s.x() + s.y() * s.y()))
      .asDiagonal();
}

Mat3 PayloadSpec::effective_inertia() const {
  return inertia ? *inertia : solid_box_inertia(mass_kg, default_payload_box_size());
}

void PayloadSpec::validate() const {
  if (!std::isfinite(mass_kg) || mass_kg < 0.0)
    throw InputError("", "payload.mass", "expected a finite mass ≥ 0 kg, got " + format_value(mass_kg));
  if (!com_offset_B.allFinite())
    throw InputError("", "payload.com_offset", "expected finite values (m), got non-finite");
  if (!inertia) return;
  const Mat3& I = *inertia;
  if (!I.allFinite())
    throw InputError("", "payload.inertia", "expected finite values (kg·m²), got non-finite");
  const double scale = std::max(1.0, I.cwiseAbs().maxCoeff());
  if ((I - I.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale)
    throw InputError("", "payload.inertia", "expected a symmetric matrix, got an asymmetric one");
  const Vec3 ev = Eigen::SelfAdjointEigenSolver<Mat3>(I, Eigen::EigenvaluesOnly).eigenvalues();
  const double tol = 1e-9 * scale;
  if (ev.minCoeff() < -tol)
    throw InputError("", "payload.inertia",
                     "expected a positive semi-definite matrix, got eigenvalue " + format_value(ev.minCoeff()));
  // Principal moments of a rigid body: the largest is at most the sum of the other two.
  if (ev(2) > ev(0) + ev(1) + tol)
    throw InputError("", "payload.inertia",
                     "expected principal moments with I3 ≤ I1 + I2, got " + format_value(ev(0)) + ", " +
                         format_value(ev(1)) + ", " + format_value(ev(2)));
}

void Simulator::Impl::apply_payload(const PayloadSpec& p) noexcept {
  payload = p;
  // With a moving part (payload_motion.cpp) the welded body keeps the rest of the mass and inertia.
  const double fixed = mover_body >= 0 ? 1.0 - settings.payload_motion.fraction : 1.0;
  const Mat3 I = fixed * (p.inertia ? *p.inertia : solid_box_inertia(p.mass_kg, desc.payload_box));
  Eigen::SelfAdjointEigenSolver<Mat3> es(I);
  Mat3 V = es.eigenvectors();
  if (V.determinant() < 0) V.col(0) = -V.col(0);
  const Quat q(V);
  const int b = payload_body;
  m->body_mass[b] = fixed * p.mass_kg;
  if (mover_body >= 0) apply_mover(p);
  m->body_sameframe[b] = 0;  // the inertial frame (offset, principal axes) differs from the body's
  for (int i = 0; i < 3; ++i) {
    m->body_ipos[3 * b + i] = p.com_offset_B(i);
    m->body_inertia[3 * b + i] = std::max(0.0, es.eigenvalues()(i));
  }
  m->body_iquat[4 * b + 0] = q.w();
  m->body_iquat[4 * b + 1] = q.x();
  m->body_iquat[4 * b + 2] = q.y();
  m->body_iquat[4 * b + 3] = q.z();
  // mj_setConst evaluates the model at qpos0 in d: keep the state around it.
  std::array<mjtNum, 7 + kNumJoints + 2> qpos;  // + the moving payload's two joints, if any
  std::array<mjtNum, 6 + kNumJoints + 2> qvel, warm;
  std::array<mjtNum, kNumJoints> ctrl;
  const mjtNum t = d->time;
  mju_copy(qpos.data(), d->qpos, m->nq);
  mju_copy(qvel.data(), d->qvel, m->nv);
  mju_copy(warm.data(), d->qacc_warmstart, m->nv);
  mju_copy(ctrl.data(), d->ctrl, m->nu);
  mj_setConst(m, d);
  mju_copy(d->qpos, qpos.data(), m->nq);
  mju_copy(d->qvel, qvel.data(), m->nv);
  mju_copy(d->qacc_warmstart, warm.data(), m->nv);
  mju_copy(d->ctrl, ctrl.data(), m->nu);
  d->time = t;
  forward();
}


void Simulator::set_payload(const PayloadSpec& payload) {
  payload.validate();
  impl_->apply_payload(payload);
}

const PayloadSpec& Simulator::payload() const { return impl_->payload; }

}  // namespace pinnpc::sim
