// The terrain of the simulator (sim/terrain.hpp): the height map against its spec, the physics'
// floor (a vertical ray onto MuJoCo's height field) against the height map, a robot standing on
// rough ground, and bad values.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/error.hpp"
#include "control/stand_controller.hpp"
#include "sim/simulator.hpp"
#include "support/models.hpp"

using namespace pinnpc;
using pinnpc::sim::Simulator;
using pinnpc::sim::Terrain;
using pinnpc::sim::TerrainSpec;

namespace {

using pinnpc::test_support::kKirinModel;

TerrainSpec rough(double h, unsigned long long seed) {
  TerrainSpec t;
  t.type = TerrainSpec::Type::rough;
  t.height_m = h;
  t.seed = seed;
  t.half_extent_m = 6.0;
  return t;
}

TerrainSpec slope(double angle, double heading) {
  TerrainSpec t;
  t.type = TerrainSpec::Type::slope;
  t.angle_rad = angle;
  t.heading_rad = heading;
  t.half_extent_m = 6.0;
  return t;
}

sim::SimSettings with(const TerrainSpec& t) {
  sim::SimSettings s;
  s.terrain = t;
  return s;
}

}  // namespace

TEST(Terrain, RoughHeightsStayWithinThePeakToPeakBoundAndTheStartIsFlat) {
  const Terrain t(rough(0.03, 7));
  EXPECT_EQ(t.nodes(), 241);  // ±6 m every 0.05 m
  EXPECT_GE(t.min_height(), -0.015);
  EXPECT_LE(t.max_height(), 0.015);
  // The bound is nearly used (a uniform lattice of ~3700 values) and the mean is ~0.
  EXPECT_GT(t.max_height() - t.min_height(), 0.025);
  double sum = 0.0;
  for (double h : t.heights()) sum += h;
  EXPECT_LT(std::abs(sum / t.heights().size()), 0.002);
  for (int r = 0; r < t.nodes(); ++r)
    for (int c = 0; c < t.nodes(); ++c)
      if (std::hypot(t.node_x(c), t.node_y(r)) <= sim::kTerrainFlatRadius) EXPECT_EQ(t.node_height(r, c), 0.0) << r << ", " << c;
  for (double x = -0.35; x <= 0.35; x += 0.01) EXPECT_EQ(t.height(x, 0.6 * x), 0.0) << x;  // cells within the disc
  // Same seed, same ground; another seed, another.
  EXPECT_EQ(Terrain(rough(0.03, 7)).heights(), t.heights());
  EXPECT_NE(Terrain(rough(0.03, 8)).heights(), t.heights());
}

TEST(Terrain, SlopeRisesAlongTheHeadingBeyondTheFlatBand) {
  const double A = 0.1, psi = 0.7;
  const Terrain t(slope(A, psi));
  const double c = std::cos(psi), s = std::sin(psi);
  // 2 m ahead along the heading: tan(A) (2 − 0.5); 2 m behind: the opposite; across: 0.
  EXPECT_NEAR(t.height(2.0 * c, 2.0 * s), std::tan(A) * 1.5, 1e-3);
  EXPECT_NEAR(t.height(-2.0 * c, -2.0 * s), -std::tan(A) * 1.5, 1e-3);
  EXPECT_NEAR(t.height(-2.0 * s, 2.0 * c), 0.0, 1e-12);
  EXPECT_EQ(t.height(0.3 * c, 0.3 * s), 0.0);
}

// MuJoCo's height field between nodes (r, c) and (r + 1, c + 1): two triangles split along the
// diagonal from node (r, c) to node (r + 1, c + 1) (fu, fv: fractions of the cell along x, y).
double triangulated(const Terrain& t, int r, int c, double fu, double fv) {
  const double h00 = t.node_height(r, c), h10 = t.node_height(r, c + 1), h01 = t.node_height(r + 1, c),
               h11 = t.node_height(r + 1, c + 1);
  return fu >= fv ? h00 + fu * (h10 - h00) + fv * (h11 - h10) : h00 + fv * (h01 - h00) + fu * (h11 - h01);
}

TEST(Terrain, ThePhysicsFloorIsTheHeightMap) {
  // A vertical ray onto MuJoCo's height field at 300 random points inside cells equals the
  // triangulation of the map's nodes (float storage: ~1e-6 of the elevation range), and the
  // bilinear ground_height of the fall check is within the bumps' variation over a cell. The
  // points keep 2.5 % of a cell off the node lines and the diagonal: MuJoCo 2.2.2's
  // mj_rayHfield can miss a ray on a cell border (it then reports its base box).
  for (const TerrainSpec& spec : {rough(0.03, 3), slope(0.15, -2.0)}) {
    Simulator sim(kKirinModel, with(spec));
    const Terrain& t = sim.terrain();
    const double tol = 1e-5 + 1e-6 * (t.max_height() - t.min_height());
    std::mt19937 rng(5);
    std::uniform_int_distribution<int> cell(0, t.nodes() - 2);
    std::uniform_real_distribution<double> frac(0.025, 0.975);
    int checked = 0;
    for (int k = 0; k < 300; ++k) {
      const int r = cell(rng), c = cell(rng);
      const double fu = frac(rng), fv = frac(rng);
      if (std::abs(fu - fv) < 0.025) continue;
      const double x = t.node_x(c) + fu * sim::kTerrainCell, y = t.node_y(r) + fv * sim::kTerrainCell;
      const double want = triangulated(t, r, c, fu, fv);
      EXPECT_NEAR(sim.ray_ground_height(x, y), want, tol) << to_string(spec.type) << " at " << x << ", " << y;
      // rough: the lattice's bumps change by at most H over 0.2 m: ≤ 0.0075 m per cell, and the
      // bilinear and triangulated surfaces differ by less than that; slope: a plane, but near
      // the flat band's edges.
      EXPECT_NEAR(sim.ground_height(x, y), want, 0.004) << to_string(spec.type) << " at " << x << ", " << y;
      ++checked;
    }
    EXPECT_GT(checked, 250);
    for (int r = 0; r < t.nodes(); r += 37)
      for (int c = 0; c < t.nodes(); c += 41) EXPECT_NEAR(sim.ground_height(t.node_x(c), t.node_y(r)), t.node_height(r, c), 1e-12);
    // Beyond the extent there is no ground.
    EXPECT_TRUE(std::isnan(sim.ray_ground_height(7.0, 0.3)));
  }
  Simulator flat(kKirinModel);
  EXPECT_NEAR(flat.ray_ground_height(1.3, -2.2), 0.0, 1e-12);
  EXPECT_EQ(flat.ground_height(1.3, -2.2), 0.0);
}

TEST(Terrain, TheRobotStandsOnRoughGround) {
  // The stand controller (blind: it assumes a flat floor) holds the robot 3 s on 3 cm rough
  // ground, then on 5 cm; the feet keep contact, the base stays at its stand height.
  for (double h : {0.03, 0.05}) {
    Simulator sim(kKirinModel, with(rough(h, 11)));
    sim.reset_standing(0.4);
    EXPECT_LT(sim.max_foot_penetration(), 1e-6);
    control::StandController c(sim.description());
    Vec12 tau;
    c.reset(sim.measure());
    for (int k = 0; k < 3000; ++k) {
      const RobotMeasurement& m = sim.measure();
      c.step(m, tau);
      sim.step(tau);
    }
    const RobotMeasurement& m = sim.measure();
    EXPECT_NEAR(m.p_WB.z(), sim.description().stand_height, 0.02) << h;
    EXPECT_FALSE(sim.torso_contact());
    for (int l = 0; l < kNumLegs; ++l) EXPECT_TRUE(m.contact[l]) << kLegNames[l];
  }
}

TEST(Terrain, BadValuesAreInputErrors) {
  auto field_of = [](const TerrainSpec& t) {
    try {
      Simulator s(kKirinModel, with(t));
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("none");
  };
  EXPECT_EQ(field_of(rough(0.0, 1)), "terrain.height");
  EXPECT_EQ(field_of(rough(0.2, 1)), "terrain.height");
  EXPECT_EQ(field_of(rough(std::nan(""), 1)), "terrain.height");
  EXPECT_EQ(field_of(slope(0.5, 0.0)), "terrain.angle");
  TerrainSpec far = rough(0.03, 1);
  far.half_extent_m = 100.0;
  EXPECT_EQ(field_of(far), "terrain.half_extent");
}
