#include "sim/terrain.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "common/error.hpp"
#include "common/random.hpp"

namespace pinnpc::sim {

namespace {

// 0 within the flat start disc, 1 beyond the blend.
double blend(double r) { return std::clamp((r - kTerrainFlatRadius) / kTerrainBlend, 0.0, 1.0); }

}  // namespace

const char* to_string(TerrainSpec::Type type) {
  switch (type) {
    case TerrainSpec::Type::rough: return "rough";
    case TerrainSpec::Type::slope: return "slope";
    default: return "flat";
  }
}

void TerrainSpec::validate() const {
  if (type == Type::rough && !(height_m > 0.0 && height_m <= 0.1))
    throw InputError("", "terrain.height", "expected a height in (0, 0.1] m, got " + format_value(height_m));
  if (type == Type::slope && !(std::abs(angle_rad) <= 0.3))
    throw InputError("", "terrain.angle", "expected an angle in [-0.3, 0.3] rad, got " + format_value(angle_rad));
  if (!std::isfinite(heading_rad))
    throw InputError("", "terrain.heading", "expected a finite heading (rad), got " + format_value(heading_rad));
  if (!(half_extent_m >= 2.0 && half_extent_m <= 50.0))
    throw InputError("", "terrain.half_extent", "expected a half extent in [2, 50] m, got " + format_value(half_extent_m));
}

Terrain::Terrain(const TerrainSpec& spec) : spec_(spec) {
  spec_.validate();
  if (spec_.flat()) return;
  const double E = spec_.half_extent_m;
  nodes_ = 2 * static_cast<int>(std::lround(E / kTerrainCell)) + 1;
  spec_.half_extent_m = (nodes_ - 1) / 2 * kTerrainCell;  // on the grid exactly
  heights_.assign(static_cast<std::size_t>(nodes_) * nodes_, 0.0);

  std::vector<double> lattice;
  int lattice_n = 0;
  if (spec_.type == TerrainSpec::Type::rough) {
    lattice_n = static_cast<int>(std::ceil(2.0 * spec_.half_extent_m / kTerrainLattice)) + 1;
    lattice.resize(static_cast<std::size_t>(lattice_n) * lattice_n);
    std::mt19937_64 rng(spec_.seed);
    for (double& v : lattice) v = (uniform01(rng) - 0.5) * spec_.height_m;
  }
  const double t = std::tan(spec_.angle_rad), cx = std::cos(spec_.heading_rad), sy = std::sin(spec_.heading_rad);
  for (int r = 0; r < nodes_; ++r) {
    for (int c = 0; c < nodes_; ++c) {
      const double x = node_x(c), y = node_y(r);
      double h = 0.0;
      if (spec_.type == TerrainSpec::Type::rough) {
        const double u = (x + spec_.half_extent_m) / kTerrainLattice, v = (y + spec_.half_extent_m) / kTerrainLattice;
        const int i = std::min(static_cast<int>(u), lattice_n - 2), j = std::min(static_cast<int>(v), lattice_n - 2);
        const double fu = u - i, fv = v - j;
        auto L = [&](int jj, int ii) { return lattice[static_cast<std::size_t>(jj) * lattice_n + ii]; };
        h = (1 - fv) * ((1 - fu) * L(j, i) + fu * L(j, i + 1)) + fv * ((1 - fu) * L(j + 1, i) + fu * L(j + 1, i + 1));
        h *= blend(std::hypot(x, y));
      } else {
        const double s = cx * x + sy * y;
        h = t * std::copysign(std::max(0.0, std::abs(s) - kTerrainFlatRadius), s);
      }
      heights_[static_cast<std::size_t>(r) * nodes_ + c] = h;
    }
  }
  const auto [lo, hi] = std::minmax_element(heights_.begin(), heights_.end());
  min_ = *lo;
  max_ = *hi;
}

double Terrain::height(double x, double y) const noexcept {
  if (nodes_ == 0) return 0.0;
  const double E = spec_.half_extent_m;
  const double u = std::clamp((x + E) / kTerrainCell, 0.0, nodes_ - 1.0);
  const double v = std::clamp((y + E) / kTerrainCell, 0.0, nodes_ - 1.0);
  const int c = std::min(static_cast<int>(u), nodes_ - 2), r = std::min(static_cast<int>(v), nodes_ - 2);
  const double fu = u - c, fv = v - r;
  return (1 - fv) * ((1 - fu) * node_height(r, c) + fu * node_height(r, c + 1)) +
         fv * ((1 - fu) * node_height(r + 1, c) + fu * node_height(r + 1, c + 1));
}

}  // namespace pinnpc::sim
