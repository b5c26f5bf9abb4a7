// The SRB model with the gyroscopic term is the exact rigid-body dynamics: its v̇ and ω̇
// must equal MuJoCo's accelerations of a free-floating box under the same feet forces —
// also for the composite body of a box and a payload welded to it (composite_srb_params).
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <array>
#include <cstring>
#include <memory>
#include <sstream>
#include <string>

#include "common/rotation.hpp"
#include "dynamics/srb_model.hpp"
#include "dynamics_test_util.hpp"

using namespace pinnpc;
using namespace pinnpc::dynamics;
using pinnpc::dynamics::test_util::Sampler;

namespace {

struct BoxBody {
  double mass;           // kg
  Vec3 diag_inertia;     // kg·m², principal moments in the inertial frame
  Quat inertial_quat;    // inertial frame in the body frame
  Vec3 com_B;            // m, inertial frame origin in the body frame
};

// A payload welded to the box: a child body without joint, solid box inertia.
struct WeldedPayload {
  double mass = 0.0;      // kg (0: none)
  Vec3 com_B = Vec3::Zero();  // m, its CoM in the box frame
  Vec3 size = Vec3::Zero();   // m, box size (inertia about its CoM, box axes = torso axes)
};

std::string box_mjcf(const BoxBody& b, const WeldedPayload& pl = {}) {
  std::ostringstream s;
  s.precision(17);
  const Quat& q = b.inertial_quat;
  s << "<mujoco model=\"srb_box\">\n"
    << "  <option gravity=\"0 0 -9.81\" timestep=\"0.001\"/>\n"
    << "  <worldbody>\n"
    << "    <body name=\"box\" pos=\"0 0 1\">\n"
    << "      <freejoint/>\n"
    << "      <inertial pos=\"" << b.com_B.x() << " " << b.com_B.y() << " " << b.com_B.z() << "\" quat=\""
    << q.w() << " " << q.x() << " " << q.y() << " " << q.z() << "\" mass=\"" << b.mass << "\" diaginertia=\""
    << b.diag_inertia.x() << " " << b.diag_inertia.y() << " " << b.diag_inertia.z() << "\"/>\n"
    << "      <geom type=\"box\" size=\"0.35 0.15 0.1\" contype=\"0\" conaffinity=\"0\"/>\n";
  if (pl.mass > 0.0) {
    const Vec3 I = box_inertia_per_kg(pl.size).diagonal() * pl.mass;
    s << "      <body name=\"payload\" pos=\"" << pl.com_B.x() << " " << pl.com_B.y() << " " << pl.com_B.z() << "\">\n"
      << "        <inertial pos=\"0 0 0\" mass=\"" << pl.mass << "\" diaginertia=\"" << I.x() << " " << I.y() << " "
      << I.z() << "\"/>\n"
      << "      </body>\n";
  }
  s << "    </body>\n"
    << "  </worldbody>\n"
    << "</mujoco>\n";
  return s.str();
}

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

std::unique_ptr<mjModel, MjModelDeleter> load_from_string(const std::string& xml) {
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "srb_box.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0) return nullptr;
  const int i = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[i], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML(name, vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  EXPECT_NE(m, nullptr) << error;
  return std::unique_ptr<mjModel, MjModelDeleter>(m);
}

// Compares f (gyroscopic on) with mj_forward's qacc at random poses, twists and forces.
void compare_with_mujoco(const BoxBody& body, unsigned seed, const WeldedPayload& payload = {}) {
  auto m = load_from_string(box_mjcf(body, payload));
  ASSERT_NE(m, nullptr);
  std::unique_ptr<mjData, MjDataDeleter> d(mj_makeData(m.get()));
  ASSERT_EQ(m->nq, 7);
  ASSERT_EQ(m->nv, 6);

  SrbParams prm;
  prm.mass = body.mass;
  const Mat3 Q = body.inertial_quat.normalized().toRotationMatrix();
  prm.inertia_B = Q * body.diag_inertia.asDiagonal() * Q.transpose();
  prm.com_B = body.com_B;
  prm.gyroscopic = true;
  const SrbParams robot = prm;
  prm = composite_srb_params(robot, payload.mass, payload.com_B, box_inertia_per_kg(payload.size) * payload.mass);
  const SrbModel model(prm);
  prm.gyroscopic = false;
  const SrbModel model_no_gyro(prm);

  Sampler s(seed);
  for (int trial = 0; trial < 20; ++trial) {
    const State x = s.state();
    const Input u = s.input();
    const FootVecs r = s.feet();
    const Mat3 R = rotation_from_rpy(x.segment<3>(sx::theta));
    const Quat q(R);
    const Vec3 w_B = R.transpose() * x.segment<3>(sx::w);

    // MuJoCo free joint: qpos = [p_W, quat_WB (w x y z)], qvel = [v_W of the body origin, ω_B].
    for (int k = 0; k < 3; ++k) {
      d->qpos[k] = x(sx::p + k);
      d->qvel[k] = x(sx::v + k);
      d->qvel[3 + k] = w_B(k);
    }
    d->qpos[3] = q.w();
    d->qpos[4] = q.x();
    d->qpos[5] = q.y();
    d->qpos[6] = q.z();
    // xfrc_applied acts at the body's CoM: the resultant and its moment about the CoM.
    const Vec3 c_W = R * body.com_B;
    Vec3 F = Vec3::Zero(), tau = Vec3::Zero();
    for (int i = 0; i < 4; ++i) {
      F += u.segment<3>(3 * i);
      tau += (r.segment<3>(3 * i) - c_W).cross(u.segment<3>(3 * i));
    }
    mju_zero(d->xfrc_applied, 6 * m->nbody);
    for (int k = 0; k < 3; ++k) {
      d->xfrc_applied[6 * 1 + k] = F(k);
      d->xfrc_applied[6 * 1 + 3 + k] = tau(k);
    }
    mj_forward(m.get(), d.get());

    // Frames agree: MuJoCo's CoM of the box minus its origin is R com_B; of the whole body,
    // R times the composite CoM.
    ASSERT_LT((Eigen::Map<const Vec3>(d->xipos + 3) - Eigen::Map<const Vec3>(d->xpos + 3) - c_W).norm(), 1e-12);
    ASSERT_LT((Eigen::Map<const Vec3>(d->subtree_com + 3) - Eigen::Map<const Vec3>(d->xpos + 3) - R * prm.com_B).norm(),
              1e-12);

    const Vec3 vdot_mj = Eigen::Map<const Vec3>(d->qacc);
    const Vec3 wdot_mj = R * Eigen::Map<const Vec3>(d->qacc + 3);  // d(R ω_B)/dt = R ω̇_B
    const State xdot = model.f(x, u, r, Payload::Zero());
    EXPECT_LT((xdot.segment<3>(sx::v) - vdot_mj).cwiseAbs().maxCoeff(), 1e-6)
        << "trial " << trial << ": f " << xdot.segment<3>(sx::v).transpose() << " mujoco " << vdot_mj.transpose();
    EXPECT_LT((xdot.segment<3>(sx::w) - wdot_mj).cwiseAbs().maxCoeff(), 1e-6)
        << "trial " << trial << ": f " << xdot.segment<3>(sx::w).transpose() << " mujoco " << wdot_mj.transpose();
    // The comparison resolves the gyroscopic term: without it the model is off.
    EXPECT_GT((model_no_gyro.f(x, u, r, Payload::Zero()).segment<3>(sx::w) - wdot_mj).norm(), 1e-3);
  }
}

TEST(SrbModelVsMujoco, PrincipalAxesComAtOrigin) {
  compare_with_mujoco({50.0, Vec3(1.0, 2.5, 3.0), Quat::Identity(), Vec3::Zero()}, 21);
}

TEST(SrbModelVsMujoco, RotatedInertialFrameGivesOffDiagonalInertia) {
  const Quat q(Eigen::AngleAxisd(0.4, Vec3(1.0, -2.0, 0.5).normalized()));
  compare_with_mujoco({42.0, Vec3(0.9, 2.2, 2.8), q, Vec3::Zero()}, 22);
}

TEST(SrbModelVsMujoco, RotatedInertiaWithComOffset) {
  const Quat q(Eigen::AngleAxisd(-0.7, Vec3(0.3, 1.0, -0.4).normalized()));
  compare_with_mujoco({55.0, Vec3(1.1, 2.4, 3.1), q, Vec3(0.04, -0.02, -0.05)}, 23);
}

// The composite body of a box and a welded payload (payload inertia and parallel-axis terms).
TEST(SrbModelVsMujoco, CompositeWithWeldedPayload) {
  const Quat q(Eigen::AngleAxisd(0.3, Vec3(0.2, 1.0, 0.1).normalized()));
  const BoxBody robot{50.0, Vec3(1.39, 3.42, 4.2), q, Vec3(-0.003, 0.0, -0.021)};
  compare_with_mujoco(robot, 24, {100.0, Vec3(0.05, -0.03, 0.0), Vec3(0.4, 0.3, 0.2)});
  compare_with_mujoco(robot, 25, {25.0, Vec3(-0.04, 0.05, 0.12), Vec3(0.2, 0.2, 0.1)});
  compare_with_mujoco(robot, 26, {60.0, Vec3(0.0, 0.0, 0.15), Vec3(0.0, 0.0, 0.0)});  // point mass
}

// composite_srb_params against the inertia of point masses summed directly.
TEST(CompositeSrbParams, EqualsDirectSumOfPointMasses) {
  // The "robot": two point masses; the payload: a third one. Composite of all three about
  // their common CoM, computed directly.
  const std::array<Vec3, 3> pos = {Vec3(0.2, 0.1, -0.05), Vec3(-0.3, -0.1, 0.0), Vec3(0.05, 0.02, 0.1)};
  const std::array<double, 3> mass = {20.0, 30.0, 40.0};
  const auto S = [](const Vec3& d) -> Mat3 { return d.squaredNorm() * Mat3::Identity() - d * d.transpose(); };
  SrbParams robot;
  robot.mass = mass[0] + mass[1];
  robot.com_B = (mass[0] * pos[0] + mass[1] * pos[1]) / robot.mass;
  robot.inertia_B = mass[0] * S(pos[0] - robot.com_B) + mass[1] * S(pos[1] - robot.com_B);
  const SrbParams c = composite_srb_params(robot, mass[2], pos[2], Mat3::Zero());
  const Vec3 com = (mass[0] * pos[0] + mass[1] * pos[1] + mass[2] * pos[2]) / 90.0;
  Mat3 I = Mat3::Zero();
  for (int i = 0; i < 3; ++i) I += mass[i] * S(pos[i] - com);
  EXPECT_DOUBLE_EQ(c.mass, 90.0);
  EXPECT_LT((c.com_B - com).norm(), 1e-15);
  EXPECT_LT((c.inertia_B - I).cwiseAbs().maxCoeff(), 1e-13);
  // No payload: the robot unchanged.
  const SrbParams same = composite_srb_params(robot, 0.0, pos[2], Mat3::Identity());
  EXPECT_EQ(same.inertia_B, robot.inertia_B);
  EXPECT_EQ(same.com_B, robot.com_B);
}

}  // namespace
