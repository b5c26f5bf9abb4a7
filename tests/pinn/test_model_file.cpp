// The model file: round trip of every field, and one-line errors naming the file and the
// object for files that are not PINN models of this version and layout.
#include <gtest/gtest.h>

#include <hdf5.h>

#include <filesystem>

#include "common/error.hpp"

#include "pinn/pinn_model.hpp"
#include "pinn_test_util.hpp"

using namespace pinnpc;
using namespace pinnpc::pinn;

namespace {

// Replaces a root attribute of an existing file (the test's way to craft bad files).
void set_root_attr(const std::string& path, const std::string& name, const std::string& value) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  H5Adelete(f, name.c_str());
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size());
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(f, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, type, value.data());
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
  H5Fclose(f);
}
void set_root_attr(const std::string& path, const std::string& name, std::int64_t value) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  H5Adelete(f, name.c_str());
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(f, name.c_str(), H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_INT64, &value);
  H5Aclose(a);
  H5Sclose(space);
  H5Fclose(f);
}

std::string error_of(const std::string& path) {
  try {
    read_model_file(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ModelFile, RoundTripsEveryField) {
  const std::string path = test_util::tmp_path("model.h5");
  ModelFile m = test_util::random_model(3, 24, Activation::silu, 1);
  m.training.losses = {1e-3, 2e-3, 3e-3, 4e-3, 5e-3, 6e-3};
  m.training.physics_weight = 0.5;
  m.training.epochs_adam = 17;
  m.training.iterations_lbfgs = 40;
  m.training.best_epoch = 12;
  m.training.seconds = 3.25;
  m.training.train_pairs = 800;
  m.training.val_pairs = 200;
  m.srb.gyroscopic = true;
  write_model_file(path, m);
  const ModelFile r = read_model_file(path);
  EXPECT_EQ(r.version, kModelFormatVersion);
  EXPECT_EQ(r.activation, Activation::silu);
  ASSERT_EQ(r.layers.size(), 4u);
  for (std::size_t l = 0; l < 4; ++l) {
    EXPECT_EQ(r.layers[l].rows, m.layers[l].rows);
    EXPECT_EQ(r.layers[l].cols, m.layers[l].cols);
    EXPECT_EQ(r.layers[l].W, m.layers[l].W);
    EXPECT_EQ(r.layers[l].b, m.layers[l].b);
  }
  EXPECT_EQ(r.norm.input_mean, m.norm.input_mean);
  EXPECT_EQ(r.norm.input_std, m.norm.input_std);
  EXPECT_EQ(r.norm.output_mean, m.norm.output_mean);
  EXPECT_EQ(r.norm.output_std, m.norm.output_std);
  EXPECT_EQ(r.norm.data_scale, m.norm.data_scale);
  EXPECT_EQ(r.t_min, m.t_min);
  EXPECT_EQ(r.t_max, m.t_max);
  EXPECT_EQ(r.payload_mass_range, m.payload_mass_range);
  EXPECT_EQ(r.payload_p_range, m.payload_p_range);
  EXPECT_EQ(r.srb.mass, m.srb.mass);
  EXPECT_EQ(r.srb.inertia_B, m.srb.inertia_B);
  EXPECT_EQ(r.srb.com_B, m.srb.com_B);
  EXPECT_EQ(r.srb.gravity, m.srb.gravity);
  EXPECT_TRUE(r.srb.gyroscopic);
  EXPECT_EQ(r.training.config_yaml, m.training.config_yaml);
  EXPECT_EQ(r.training.data_source, m.training.data_source);
  EXPECT_EQ(r.training.physics_weight, 0.5);
  EXPECT_EQ(r.training.epochs_adam, 17);
  EXPECT_EQ(r.training.iterations_lbfgs, 40);
  EXPECT_EQ(r.training.best_epoch, 12);
  EXPECT_EQ(r.training.seconds, 3.25);
  EXPECT_EQ(r.training.train_pairs, 800);
  EXPECT_EQ(r.training.val_pairs, 200);
  EXPECT_EQ(r.training.losses.val_total, 6e-3);
  EXPECT_EQ(r.training.history_columns, m.training.history_columns);
  EXPECT_EQ(r.training.history, m.training.history);

  // The kernel loaded from the file computes what the in-memory model computes.
  const PinnModel a(m), b = PinnModel::load(path);
  PinnWorkspace wa(a), wb(b);
  test_util::Sampler s(2);
  const State x0 = s.state();
  const Input u = s.forces(800.0, x0(5));
  const FootVecs rc = s.feet(x0(5));
  const dynamics::Payload w(30.0, 0.1, -0.2, 0.0);
  EXPECT_EQ(a.predict(wa, x0, u, rc, 0.02, w), b.predict(wb, x0, u, rc, 0.02, w));
  std::filesystem::remove(path);
}

TEST(ModelFile, RejectsOtherFormatsVersionsAndLayouts) {
  const std::string path = test_util::tmp_path("bad_model.h5");
  const ModelFile m = test_util::random_model(2, 8, Activation::relu, 3);

  write_model_file(path, m);
  set_root_attr(path, "version", std::int64_t{99});
  EXPECT_EQ(error_of(path), path + ": /: expected attribute version = 1 … 2, got 99");

  write_model_file(path, m);
  set_root_attr(path, "form", std::string("hybrid"));
  EXPECT_EQ(error_of(path), path + ": /: expected attribute form = direct | residual, got 'hybrid'");

  // A model with contact inputs whose file says it has none: the input layout disagrees.
  write_model_file(path, test_util::random_model(2, 8, Activation::relu, 3, ModelForm::direct, true));
  set_root_attr(path, "contact_inputs", std::int64_t{0});
  EXPECT_NE(error_of(path).find(path + ": /: expected attribute input_names = 'roll0,pitch0,"), std::string::npos);

  write_model_file(path, m);
  set_root_attr(path, "format", std::string("pinnpc-dataset"));
  EXPECT_EQ(error_of(path), path + ": /: expected attribute format = 'pinnpc-pinn', got 'pinnpc-dataset'");

  write_model_file(path, m);
  set_root_attr(path, "activation", std::string("gelu"));
  EXPECT_EQ(error_of(path), path + ": /: expected attribute activation = relu | tanh | silu, got 'gelu'");

  write_model_file(path, m);
  set_root_attr(path, "input_names", std::string("x,y"));
  EXPECT_NE(error_of(path).find(path + ": /: expected attribute input_names = 'roll0,pitch0,vH0_x"), std::string::npos);

  EXPECT_EQ(error_of(path + ".missing"), path + ".missing: file not found");
  std::filesystem::remove(path);
}

TEST(ModelFile, ValidationNamesTheBadField) {
  const std::string path = test_util::tmp_path("invalid_model.h5");
  auto expect_error = [&](const ModelFile& m, const std::string& msg) {
    try {
      write_model_file(path, m);
      FAIL() << "no error for " << msg;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), msg);
    }
    EXPECT_FALSE(std::filesystem::exists(path));
  };
  ModelFile m = test_util::random_model(2, 8, Activation::relu, 4);
  m.layers[1].cols = 7;
  m.layers[1].W.resize(8 * 7);
  expect_error(m, path + ": network/W1: expected 8×8, got 8×7");

  m = test_util::random_model(2, 8, Activation::relu, 4);
  m.norm.input_std[5] = 0.0;
  expect_error(m, path + ": normalization/input_std: expected values > 0, got 0.000000");

  m = test_util::random_model(2, 8, Activation::relu, 4);
  m.norm.output_mean.pop_back();
  expect_error(m, path + ": normalization/output_mean: expected 12 values, got 11");

  m = test_util::random_model(2, 8, Activation::relu, 4);
  m.t_max = 0.0;
  expect_error(m, path + ": t_max: expected 0 <= t_min <= t_max, t_max > 0, got t_min 0.010000, t_max 0.000000");

  m = test_util::random_model(2, 8, Activation::relu, 4);
  m.layers.back().b[3] = std::nan("");
  expect_error(m, path + ": network/b2: expected finite values, got a non-finite one");

  // Contact inputs need 41 input columns; a version-1 file cannot hold the options.
  m = test_util::random_model(2, 8, Activation::relu, 4);
  m.contact_inputs = true;
  expect_error(m, path + ": network/W0: expected 8×41, got 8×37");
  m = test_util::random_model(2, 8, Activation::relu, 4, ModelForm::residual);
  m.version = 1;
  expect_error(m, path + ": version: expected 2 for a model with options (form, contact inputs), got 1");
  m = test_util::random_model(2, 8, Activation::relu, 4, ModelForm::residual);
  m.force_inputs = false;
  expect_error(m, path + ": network/W0: expected zero columns on the force features (force_inputs 0), got " +
                      std::to_string(m.layers[0].W[feat::F]));
  m = test_util::random_model(2, 8, Activation::relu, 4);
  m.force_inputs = false;
  expect_error(m, path + ": force_inputs: expected 1 (force inputs) for the direct form, got 0");
  m = test_util::random_model(2, 8, Activation::relu, 4, ModelForm::residual);
  m.payload_offset_z = 2.0;
  expect_error(m, path + ": srb/payload_offset_z: expected a height within ±1 m, got 2.000000");
}

TEST(ModelFile, RoundTripsTheModelOptions) {
  const std::string path = test_util::tmp_path("model_options.h5");
  ModelFile m = test_util::random_model(2, 16, Activation::tanh, 5, ModelForm::residual, true,
                                        dynamics::PayloadModel::composite);
  m.payload_offset_z = 0.12;
  write_model_file(path, m);
  const ModelFile r = read_model_file(path);
  EXPECT_EQ(r.form, ModelForm::residual);
  EXPECT_TRUE(r.contact_inputs);
  EXPECT_EQ(r.num_features(), 41);
  EXPECT_EQ(r.payload_offset_z, 0.12);
  EXPECT_EQ(r.payload.model, dynamics::PayloadModel::composite);
  EXPECT_EQ(r.layers[0].W, m.layers[0].W);
  EXPECT_EQ(r.norm.input_std, m.norm.input_std);
  std::filesystem::remove(path);
}

// Files of format version 1 (before the model options; the first shipped models) still load:
// as the direct form with the 37 inputs. The shipped default model is such a file.
TEST(ModelFile, VersionOneFilesLoadAsThePapersForm) {
  const std::string shipped = std::string(PINNPC_SOURCE_DIR) + "/models/pinn/kirin-paper.h5";
  const ModelFile r = read_model_file(shipped);
  EXPECT_EQ(r.version, 1);
  EXPECT_EQ(r.form, ModelForm::direct);
  EXPECT_FALSE(r.contact_inputs);
  EXPECT_EQ(r.num_features(), kNumFeatures);
  EXPECT_EQ(r.payload_offset_z, 0.0);
  // Written back it stays a version-1 file that reads the same.
  const std::string path = test_util::tmp_path("v1_model.h5");
  write_model_file(path, r);
  const ModelFile back = read_model_file(path);
  EXPECT_EQ(back.version, 1);
  EXPECT_EQ(back.layers[2].W, r.layers[2].W);
  std::filesystem::remove(path);
}

}  // namespace
