#include "sim/simulator_impl.hpp"

#include <algorithm>
#include <cmath>
#include <regex>
#include <sstream>
#include <string_view>

#include "common/text.hpp"

namespace pinnpc::sim {

namespace {

constexpr const char* kTerrainHfield = "pinnpc_terrain";
constexpr double kTerrainBase = 0.1;  // m, thickness of the height field's solid base below its lowest point

}  // namespace

std::string terrain_model_text(const std::string& path, const std::string& floor, const Terrain& terrain) {
  std::string text = read_text(path);
  auto fail = [&](const std::string& what) { throw InputError(path, floor, what); };
  std::smatch match;
  std::string quoted;
  for (const char c : floor) {
    if (std::string_view(".[]{}()*+?^$|\\").find(c) != std::string_view::npos) quoted.push_back('\\');
    quoted.push_back(c);
  }
  if (!std::regex_search(text, match, std::regex(R"(<geom\b[^>]*\bname\s*=\s*")" + quoted + R"("[^>]*/>)")))
    fail("expected a self-closing <geom name=\"" + floor + "\" type=\"plane\" .../> to replace with the terrain, not found");
  std::string tag = match.str();
  const std::regex type_re(R"(\btype\s*=\s*"plane")"), size_re(R"(\s+size\s*=\s*"[^"]*")"),
      pos_re(R"(\s(pos|quat|euler|axisangle|xyaxes|zaxis)\s*=)");
  if (!std::regex_search(tag, type_re)) fail("expected the floor geom to be a plane (type=\"plane\"), got another type");
  if (std::regex_search(tag, pos_re)) fail("expected the floor plane at the origin (no pos or orientation) to build the terrain");
  tag = std::regex_replace(tag, type_re, std::string("type=\"hfield\" hfield=\"") + kTerrainHfield + "\"");
  tag = std::regex_replace(tag, size_re, "");
  std::ostringstream pos;
  pos.precision(17);
  pos << "<geom pos=\"0 0 " << terrain.min_height() << "\"";
  tag.replace(0, 5, pos.str());
  const std::size_t at = static_cast<std::size_t>(match.position(0));
  text.replace(at, static_cast<std::size_t>(match.length(0)), tag);
  const std::size_t world = text.find("<worldbody");
  if (world == std::string::npos) fail("expected a <worldbody>, not found");
  std::ostringstream asset;
  asset.precision(17);
  const double E = terrain.spec().half_extent_m;
  asset << "<asset><hfield name=\"" << kTerrainHfield << "\" nrow=\"" << terrain.nodes() << "\" ncol=\""
        << terrain.nodes() << "\" size=\"" << E << ' ' << E << ' '
        << std::max(terrain.max_height() - terrain.min_height(), 1e-6) << ' ' << kTerrainBase << "\"/></asset>\n  ";
  text.insert(world, asset.str());
  return text;
}

// The terrain's heights into the height field, normalized to [0, 1] of its elevation range
// (MuJoCo: z = geom z + data · size[2]; the geom sits at the lowest height).
void Simulator::Impl::fill_hfield() {
  hfield = mj_name2id(m, mjOBJ_HFIELD, kTerrainHfield);
  const int n = terrain->nodes();
  if (hfield < 0 || m->hfield_nrow[hfield] != n || m->hfield_ncol[hfield] != n) fail("the terrain's height field did not load");
  float* data = m->hfield_data + m->hfield_adr[hfield];
  const double lo = terrain->min_height(), range = m->hfield_size[4 * hfield + 2];
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c)
      data[r * n + c] = static_cast<float>((terrain->node_height(r, c) - lo) / range);
}


const Terrain& Simulator::terrain() const { return *impl_->terrain; }

double Simulator::ground_height(double x, double y) const noexcept { return impl_->terrain->height(x, y); }

double Simulator::ray_ground_height(double x, double y) const {
  const Impl& s = *impl_;
  const mjtNum top = s.terrain->max_height() + 1.0;
  const mjtNum pnt[3] = {x, y, top}, vec[3] = {0.0, 0.0, -1.0};
  const int g = s.floor_geom;
  const mjtNum dist = s.hfield >= 0 ? mj_rayHfield(s.m, s.d, g, pnt, vec)
                                    : mju_rayGeom(s.d->geom_xpos + 3 * g, s.d->geom_xmat + 9 * g, s.m->geom_size + 3 * g,
                                                  pnt, vec, s.m->geom_type[g]);
  return dist < 0.0 ? std::nan("") : top - dist;
}

}  // namespace pinnpc::sim
