// The shipped default model (models/pinn/kirin-paper.h5, docs/pinn.md): it loads, has the
// paper's network, and predicts a freshly simulated trot with a payload heavier than any of
// its training draws (115 kg, trained on 25–100 kg) one step of 0.03 s ahead within the
// bounds below.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "experiments/datagen/datagen.hpp"
#include "pinn/evaluation.hpp"
#include "pinn/pinn_model.hpp"

using namespace pinnpc;
using namespace pinnpc::pinn;

namespace {

const std::string kModel = std::string(PINNPC_SOURCE_DIR) + "/models/pinn/kirin-paper.h5";

// One-step RMSE bounds on the 115 kg trot, set at about twice the errors of the first shipped
// model (paper payload physics: 1.16e-4 m, 2.45e-4 rad, 3.95e-3 m/s) and kept since
// (composite physics: 9.35e-5 m, 2.10e-4 rad, 4.38e-3 m/s; with force-jittered physics, the
// current one: 1.96e-4 m, 3.24e-4 rad, 4.65e-3 m/s; docs/pinn.md).
constexpr double kMaxPositionM = 2.5e-4;
constexpr double kMaxOrientationRad = 5.0e-4;
constexpr double kMaxVelocityMps = 8.0e-3;

TEST(DefaultModel, LoadsWithThePapersNetwork) {
  const PinnModel m = PinnModel::load(kModel);
  EXPECT_EQ(m.hidden_layers(), 4);
  EXPECT_EQ(m.hidden_width(), 96);
  EXPECT_EQ(m.file().activation, Activation::relu);
  EXPECT_DOUBLE_EQ(m.t_max(), 0.03);
  EXPECT_GT(m.file().training.physics_weight, 0.0);
  EXPECT_GE(m.file().payload_mass_range[0], 24.0);
  EXPECT_LE(m.file().payload_mass_range[1], 101.0);
}

TEST(DefaultModel, PredictsATrotWithAPayloadOutsideItsTrainingDraws) {
  const PinnModel m = PinnModel::load(kModel);
  ASSERT_LT(m.file().payload_mass_range[1], 115.0);  // the payload below is outside the draws

  const std::string dir = std::filesystem::temp_directory_path() / ("pinnpc_default_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string cfg = dir + "/heavy.yaml";
  std::ofstream(cfg) << "robot: " << PINNPC_SOURCE_DIR << "/models/kirin/kirin.xml\n"
                     << "seed: 11\ninstances: 1\nduration: 4.0\nsample_rate: 100.0\n"
                        "payload: {mass: [115.0, 115.0], com_offset_xy: [-0.03, 0.03], com_offset_z: 0.0}\n"
                        "identification: {method: opi, max_time: 3.0}\n"
                        "controller: {name: cmpc, mass_model: estimate}\n"
                        "gait: {type: trot, period: 0.4, duty: 0.5}\n"
                        "excitation: {yaw: 2.95, speed: [0.2, 0.2], height: [0.38, 0.38], pitch: [-0.05, -0.05], "
                        "pushes: 0}\n";
  experiments::DatagenOptions o;
  o.out = dir + "/heavy.h5";
  o.threads = 1;
  o.progress = false;
  experiments::generate_dataset(experiments::load_datagen_config(cfg), o);

  const DatasetReader reader(o.out);
  ASSERT_EQ(reader.size(), 1u);
  EXPECT_NEAR(reader.summaries()[0].payload_mass_kg, 115.0, 1e-9);
  const EvalResult e = evaluate_predictors(reader, {reader.summaries()[0].index}, m, m, m.file().srb, EvalSettings{},
                                           m.file().payload);
  EXPECT_GT(e.one_step_count, 300);
  const StateErrors& pinn = e.one_step[0];
  std::printf("115 kg trot, one-step RMSE: pinn %.3g m %.3g rad %.3g m/s; srb_identified %.3g m %.3g rad %.3g m/s\n",
              pinn.position_m, pinn.orientation_rad, pinn.velocity_mps, e.one_step[3].position_m,
              e.one_step[3].orientation_rad, e.one_step[3].velocity_mps);
  EXPECT_LT(pinn.position_m, kMaxPositionM);
  EXPECT_LT(pinn.orientation_rad, kMaxOrientationRad);
  EXPECT_LT(pinn.velocity_mps, kMaxVelocityMps);
  // And a useful one there: far better than the SRB model that ignores the payload, and
  // better in orientation than the SRB model with the identified payload (measured 2.2×).
  EXPECT_LT(pinn.velocity_mps, 0.1 * e.one_step[2].velocity_mps);
  EXPECT_LT(pinn.orientation_rad, 0.5 * e.one_step[3].orientation_rad);
  std::filesystem::remove_all(dir);
}

}  // namespace
