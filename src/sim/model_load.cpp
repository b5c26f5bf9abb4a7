#include "sim/simulator_impl.hpp"

#include "common/text.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>
#include <mutex>

namespace pinnpc::sim {

namespace {

// MuJoCo's default warning handler appends to MUJOCO_LOG.TXT in the working directory; the
// simulator reports the conditions that matter through diverged() instead.
void silent_warning(const char*) {}

void install_warning_handler() {
  static std::once_flag once;
  std::call_once(once, [] { mju_user_warning = silent_warning; });
}

}  // namespace

void Simulator::Impl::load() {
  if (!std::filesystem::exists(path)) fail("file not found");
  map = load_robot_map(path, settings.missing_pinn);
  install_warning_handler();
  char err[1000] = "";
  const bool moving = settings.payload_motion.moving();
  if (terrain->spec().flat() && !moving) {
    m = mj_loadXML(path.c_str(), nullptr, err, sizeof(err));
  } else {
    // The edited text is loaded from memory (MuJoCo's virtual file system), never written.
    std::string text = terrain->spec().flat() ? read_text(path) : terrain_model_text(path, map.floor, *terrain);
    if (moving) text = payload_motion_text(std::move(text));
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    const std::string name = "pinnpc_terrain_model.xml";
    if (mj_makeEmptyFileVFS(vfs.get(), name.c_str(), static_cast<int>(text.size())) != 0)
      fail("MuJoCo's virtual file system refused the terrain model");
    const int file = mj_findFileVFS(vfs.get(), name.c_str());
    std::memcpy(vfs->filedata[file], text.data(), text.size());
    m = mj_loadXML(name.c_str(), vfs.get(), err, sizeof(err));
    mj_deleteVFS(vfs.get());
  }
  if (!m) fail(std::string("MuJoCo could not load the model") + (terrain->spec().flat() ? "" : " with the terrain") +
               (moving ? " with the moving payload" : "") + ": " + err);
  if (!terrain->spec().flat()) fill_hfield();
  // MuJoCo accepts any number in <option>: a NaN or an infinity there makes the first step diverge.
  const mjOption& o = m->opt;
  const double opts[] = {o.timestep, o.impratio, o.tolerance, o.gravity[0], o.gravity[1], o.gravity[2],
                         o.density, o.viscosity, o.wind[0], o.wind[1], o.wind[2], o.o_margin};
  for (const double v : opts)
    if (!std::isfinite(v)) throw InputError(path, "option", "expected finite simulation options, got " + format_value(v));
  d = mj_makeData(m);
  if (!settings.clamp_torques) m->opt.disableflags |= mjDSBL_CLAMPCTRL;

  const RobotMap& n = map;
  torso_body = id(mjOBJ_BODY, n.torso, "body");
  payload_body = id(mjOBJ_BODY, n.payload, "body");
  floor_geom = id(mjOBJ_GEOM, n.floor, "geom");
  key_stand = id(mjOBJ_KEY, n.keyframe, "keyframe");
  if (m->body_jntnum[torso_body] != 1 || m->jnt_type[m->body_jntadr[torso_body]] != mjJNT_FREE ||
      m->jnt_qposadr[m->body_jntadr[torso_body]] != 0)
    fail("expected the torso '" + n.torso + "' to have a single free joint first in qpos");
  if (m->body_geomnum[torso_body] < 1) fail("expected the torso '" + n.torso + "' to have a geom (its collision body)");
  torso_geom = m->body_geomadr[torso_body];
  if (m->body_parentid[payload_body] != torso_body || m->body_jntnum[payload_body] != 0)
    fail("expected body '" + n.payload + "' to be a child of '" + n.torso + "' without joints");
  const int extra = moving ? 2 : 0;  // the moving payload's slide joints
  if (m->nq != 7 + kNumJoints + extra || m->nv != 6 + kNumJoints + extra)
    fail("expected four legs of 3 joints (12 joints) besides the free joint, got " + std::to_string(m->nv - 6 - extra) +
         " joint DoF");
  if (moving) resolve_mover();

  for (int l = 0; l < kNumLegs; ++l) resolve_leg(l);
  knee = m->jnt_type[jnt_id[2]] == mjJNT_SLIDE ? KneeType::prismatic : KneeType::revolute;
  for (int l = 1; l < kNumLegs; ++l)
    if ((m->jnt_type[jnt_id[l * kJointsPerLeg + 2]] == mjJNT_SLIDE) != (knee == KneeType::prismatic))
      fail("expected every KFE joint of one kind (all hinges or all slides), got both");
  resolve_imu();
  check_conventions();
  // The MJCF's <option timestep> (checked once the model is the robot expected) must be the
  // step the simulation runs at (settings.timestep, the control rate): overriding it
  // silently would run a model tuned for one step at another.
  if (std::abs(m->opt.timestep - settings.timestep) > 1e-9 * settings.timestep)
    throw InputError(path, "option.timestep",
                     "expected " + format_value(settings.timestep) + " s (the simulation and control step), got " +
                         format_value(m->opt.timestep) + (std::abs(m->opt.timestep - 0.002) < 1e-15 ? " (MuJoCo's default)" : ""));
  jacp.assign(3 * static_cast<std::size_t>(m->nv), 0.0);
}

}  // namespace pinnpc::sim
