#pragma once
// The ground of a simulation (docs/scenarios.md "Terrain"): flat (the model's plane), rough
// (seeded random bumps) or a slope, all built by the simulator as a MuJoCo height field that
// replaces the model's `floor` plane (its geom keeps the name "floor" and its contact
// settings). This header does not include MuJoCo: `Terrain` is the height map itself, the
// same numbers the simulator writes into the height field, so tests and the fall check use it
// without the physics.
//
// Grid: nodes every kTerrainCell m over [−E, E]² (E = half_extent_m) around the world origin,
// row r at y = −E + r·cell, column c at x = −E + c·cell (MuJoCo's hfield layout, row-major).
// The robot starts at the origin; a disc of kTerrainFlatRadius m around it is at height 0
// (flat enough to stand), the terrain blending in linearly over the next kTerrainBlend m.
//   rough: h = w(r) · bilinear interpolation of a lattice (spacing kTerrainLattice m) of
//          values uniform in [−H/2, H/2], drawn from mt19937_64(seed) row by row: every height
//          is within ±H/2 (H is the peak-to-peak bound), mean 0 (the blind controllers assume
//          a floor at z = 0).
//   slope: h = tan(A) · sign(s) · max(0, |s| − kTerrainFlatRadius), s = (x, y)·(cos ψ, sin ψ):
//          a plane of angle A rising along heading ψ (uphill ahead for A > 0, downhill behind),
//          with the flat band |s| ≤ kTerrainFlatRadius across the start.
// Between nodes MuJoCo's surface is its triangulation of the nodes; height() interpolates
// bilinearly (equal at the nodes, within the local curvature between them).
#include <string>
#include <vector>

namespace pinnpc::sim {

inline constexpr double kTerrainCell = 0.05;        // m, height-field node spacing
inline constexpr double kTerrainLattice = 0.2;      // m, spacing of the rough terrain's random lattice
inline constexpr double kTerrainFlatRadius = 0.5;   // m, flat start area around the origin
inline constexpr double kTerrainBlend = 0.3;        // m, blend from flat to the full terrain

struct TerrainSpec {
  enum class Type { flat, rough, slope } type = Type::flat;
  double height_m = 0.0;      // rough: peak-to-peak bound H, m, in (0, 0.1]
  unsigned long long seed = 1;  // rough: seed of the lattice's generator
  double angle_rad = 0.0;     // slope: A, rad, in [−0.3, 0.3]
  double heading_rad = 0.0;   // slope: ψ, rad, the direction of ascent (the run's initial heading)
  double half_extent_m = 10.0;  // E, m, in [2, 50]: the terrain's extent; beyond it there is no ground
  bool flat() const { return type == Type::flat; }
  // Throws InputError("", "terrain.<field>", "expected …, got …").
  void validate() const;
};

const char* to_string(TerrainSpec::Type type);

class Terrain {
 public:
  explicit Terrain(const TerrainSpec& spec);  // validates (throws InputError)
  const TerrainSpec& spec() const { return spec_; }
  // m, ground height at world (x, y): 0 for flat; the grid's bilinear interpolation otherwise
  // (clamped to the grid's border beyond it). Allocation-free.
  double height(double x, double y) const noexcept;
  // The grid (empty for flat): nodes per side and the heights, row-major (row = y).
  int nodes() const { return nodes_; }
  const std::vector<double>& heights() const { return heights_; }
  double min_height() const { return min_; }
  double max_height() const { return max_; }
  // m, the height at node (row, col).
  double node_height(int row, int col) const { return heights_[static_cast<std::size_t>(row) * nodes_ + col]; }
  double node_x(int col) const { return -spec_.half_extent_m + col * kTerrainCell; }
  double node_y(int row) const { return -spec_.half_extent_m + row * kTerrainCell; }

 private:
  TerrainSpec spec_;
  int nodes_ = 0;
  std::vector<double> heights_;
  double min_ = 0.0, max_ = 0.0;
};

}  // namespace pinnpc::sim
