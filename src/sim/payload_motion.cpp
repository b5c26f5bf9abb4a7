// The moving payload part (SimSettings::payload_motion, docs/robustness.md "Moving payloads"):
// a body with two slide joints (torso x and y) added as the torso's last child in the model text,
// so that its joints follow the legs' in qpos (indices 19 and 20) and the keyframes get two zeros.
#include <Eigen/Eigenvalues>
#include <cmath>
#include <regex>
#include <sstream>

#include "sim/simulator_impl.hpp"

namespace pinnpc::sim {

namespace {

constexpr const char* kMoverBody = "pinnpc_payload_mover";
constexpr const char* kMoverJoint[2] = {"pinnpc_payload_mover_x", "pinnpc_payload_mover_y"};
constexpr double kMoverMinMass = 1e-4;  // kg, the moving part's mass when the payload has none (a joint needs one)

// The end of the element whose start tag begins at `open` (the index just past its </body>):
// nested <body> elements counted, self-closing ones not.
std::size_t body_end(const std::string& text, std::size_t open) {
  int depth = 0;
  std::size_t i = open;
  const std::regex tag(R"(<(/?)body\b[^>]*?(/?)>)");
  for (auto it = std::sregex_iterator(text.begin() + static_cast<std::ptrdiff_t>(i), text.end(), tag);
       it != std::sregex_iterator(); ++it) {
    const std::smatch& t = *it;
    if (t[1].length() > 0) {
      if (--depth == 0) return i + static_cast<std::size_t>(t.position(0));
    } else if (t[2].length() == 0) {
      ++depth;
    }
  }
  return std::string::npos;
}

}  // namespace

const char* to_string(PayloadMotion::Type type) {
  switch (type) {
    case PayloadMotion::Type::slide: return "slide";
    case PayloadMotion::Type::slosh: return "slosh";
    case PayloadMotion::Type::none: break;
  }
  return "none";
}

void PayloadMotion::validate() const {
  if (!moving()) return;
  auto in = [](double v, double lo, double hi, bool open_lo, const char* field) {
    if (!std::isfinite(v) || v > hi || (open_lo ? v <= lo : v < lo))
      throw InputError("", std::string("payload.motion.") + field,
                       std::string("expected a value in ") + (open_lo ? "(" : "[") + format_value(lo) + ", " +
                           format_value(hi) + "], got " + format_value(v));
  };
  in(fraction, 0.0, 1.0, true, "fraction");
  in(range_m, 0.0, 0.3, true, "range");
  in(frequency_hz, 0.2, 20.0, false, "frequency");
  in(damping_ratio, 0.0, 2.0, false, "damping_ratio");
  in(friction, 0.0, 1.0, false, "friction");
}

std::string Simulator::Impl::payload_motion_text(std::string text) const {
  std::smatch match;
  const std::regex torso_re("<body\\b[^>]*\\bname\\s*=\\s*\"" + std::regex_replace(map.torso, std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)") +
                            "\"[^>]*>");
  if (!std::regex_search(text, match, torso_re))
    fail("expected a <body name=\"" + map.torso + "\"> element to carry the moving payload, not found");
  const std::size_t end = body_end(text, static_cast<std::size_t>(match.position(0)));
  if (end == std::string::npos) fail("expected the torso body '" + map.torso + "' to be closed by </body>, not found");
  std::ostringstream b;
  b.precision(17);
  const double r = settings.payload_motion.range_m;
  b << "<body name=\"" << kMoverBody << "\" pos=\"0 0 0\">";
  for (int i = 0; i < 2; ++i)
    b << "<joint name=\"" << kMoverJoint[i] << "\" type=\"slide\" axis=\"" << (i == 0 ? "1 0 0" : "0 1 0")
      << "\" limited=\"true\" range=\"" << -r << ' ' << r << "\"/>";
  b << "<inertial pos=\"0 0 0\" mass=\"" << kMoverMinMass << "\" diaginertia=\"1e-8 1e-8 1e-8\"/></body>\n";
  text.insert(end, b.str());
  // Every keyframe's qpos and qvel get the two joints' zeros at their end.
  const std::regex key_re(R"(<key\b[^>]*>)"), vec_re(R"(\b(qpos|qvel)\s*=\s*"([^"]*)\")");
  std::string out;
  auto from = text.cbegin();
  for (auto it = std::sregex_iterator(text.begin(), text.end(), key_re); it != std::sregex_iterator(); ++it) {
    out.append(from, text.cbegin() + it->position(0));
    out += std::regex_replace(it->str(), vec_re, "$1=\"$2 0 0\"");
    from = text.cbegin() + it->position(0) + it->length(0);
  }
  out.append(from, text.cend());
  return out;
}

void Simulator::Impl::resolve_mover() {
  mover_body = id(mjOBJ_BODY, kMoverBody, "body");
  for (int i = 0; i < 2; ++i) {
    const int j = id(mjOBJ_JOINT, kMoverJoint[i], "joint");
    if (m->jnt_qposadr[j] != 7 + kNumJoints + i)
      fail("expected the torso's subtree to hold every joint of the model, for the moving payload's joints to "
           "follow the legs' in qpos");
    mover_dof[static_cast<std::size_t>(i)] = m->jnt_dofadr[j];
  }
}

// The payload's moving part: `fraction` of its mass (and of its rotational inertia) on the
// slide joints at its CoM, with the spring and damper (slosh) or the floor's friction (slide).
void Simulator::Impl::apply_mover(const PayloadSpec& p) noexcept {
  const PayloadMotion& pm = settings.payload_motion;
  const double f = pm.fraction, ms = std::max(f * p.mass_kg, kMoverMinMass);
  const Mat3 I = p.inertia ? *p.inertia : solid_box_inertia(p.mass_kg, desc.payload_box);
  Eigen::SelfAdjointEigenSolver<Mat3> es(f * I);
  m->body_mass[mover_body] = ms;
  for (int i = 0; i < 3; ++i) {
    m->body_pos[3 * mover_body + i] = p.com_offset_B(i);
    m->body_inertia[3 * mover_body + i] = std::max(1e-8, es.eigenvalues()(i));
  }
  Mat3 V = es.eigenvectors();
  if (V.determinant() < 0) V.col(0) = -V.col(0);
  const Quat q(V);
  m->body_iquat[4 * mover_body + 0] = q.w();
  m->body_iquat[4 * mover_body + 1] = q.x();
  m->body_iquat[4 * mover_body + 2] = q.y();
  m->body_iquat[4 * mover_body + 3] = q.z();
  m->body_sameframe[mover_body] = 0;
  const double w = 2.0 * M_PI * pm.frequency_hz, g = std::abs(m->opt.gravity[2]);
  for (int i = 0; i < 2; ++i) {
    const int dof = mover_dof[static_cast<std::size_t>(i)], j = m->dof_jntid[dof];
    const bool slosh = pm.type == PayloadMotion::Type::slosh;
    m->jnt_stiffness[j] = slosh ? ms * w * w : 0.0;
    m->dof_damping[dof] = slosh ? 2.0 * pm.damping_ratio * ms * w : 0.0;
    m->dof_frictionloss[dof] = slosh ? 0.0 : pm.friction * ms * g;
    m->dof_armature[dof] = 0.0;
    m->jnt_range[2 * j] = -pm.range_m;
    m->jnt_range[2 * j + 1] = pm.range_m;
    m->qpos_spring[m->jnt_qposadr[j]] = 0.0;
  }
}

}  // namespace pinnpc::sim
