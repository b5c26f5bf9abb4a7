#pragma once
// The PINN model file (HDF5, layout in docs/model.md): weights, normalization, input and
// output layout, activation, T and payload ranges, the SRB physics the network was trained
// with, the training configuration, losses and loss curves. Written by the trainer, read by
// PinnModel and eval-model.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dynamics/srb_params.hpp"
#include "pinn/layout.hpp"

namespace pinnpc::pinn {

// Bumped when the layout changes; readers accept versions 1 (the paper's form, 37 inputs:
// read as form direct without contact inputs) and 2 (adds the model options) and reject others.
inline constexpr std::int64_t kModelFormatVersion = 2;
inline constexpr std::int64_t kModelFormatOldestVersion = 1;
inline constexpr const char* kModelFormatName = "pinnpc-pinn";

// One affine layer y = W x + b.
struct DenseLayer {
  int rows = 0;              // output size
  int cols = 0;              // input size
  std::vector<double> W;     // (rows × cols) row-major
  std::vector<double> b;     // (rows)
};

// Affine normalization of the network's inputs and outputs, from the training split
// (layout.hpp): z = (features − input_mean) / input_std, rate = output_mean + output_std ⊙ N.
struct Normalization {
  std::vector<double> input_mean;   // (37, or 41 with contact inputs) units of the features
  std::vector<double> input_std;    // (same) > 0
  std::vector<double> output_mean;  // (12) units of x per s
  std::vector<double> output_std;   // (12) > 0; also the scale of the physics residual
  std::vector<double> data_scale;   // (12) > 0, σ of the labels Δ_H(T): scale of the data loss
};

// Losses of the kept (best-validation) weights, in normalized units (docs/pinn.md).
struct Losses {
  double train_data = 0.0, train_physics = 0.0, train_total = 0.0;
  double val_data = 0.0, val_physics = 0.0, val_total = 0.0;
};

// What training did (informational; not needed for inference).
struct TrainingRecord {
  std::string config_yaml;      // the trainer settings, YAML
  std::string data_source;      // where the pairs came from (dataset path or "synthetic …")
  double physics_weight = 1.0;  // λ in loss = data + λ · physics (0: data-only network)
  std::int64_t epochs_adam = 0;       // Adam epochs run
  std::int64_t iterations_lbfgs = 0;  // L-BFGS iterations run
  std::int64_t best_epoch = 0;        // history row of the kept weights
  double seconds = 0.0;               // wall time of training, s
  std::int64_t train_pairs = 0, val_pairs = 0;
  Losses losses;
  // Loss curves: one row per epoch (Adam) or per L-BFGS round, columns `history_columns`.
  std::vector<std::string> history_columns;
  std::vector<double> history;  // (rows × history_columns.size()) row-major
};

struct ModelFile {
  std::int64_t version = kModelFormatVersion;
  Activation activation = Activation::relu;
  ModelForm form = ModelForm::direct;  // direct (the paper's) | residual on one SRB RK4 step
  bool contact_inputs = false;      // the 4 planned stance flags are inputs (41 features)
  // false: the network does not use the foot forces (the columns of W0 on the 12 force
  // features are zero), so ∂x/∂u is the residual form's SRB step's alone; residual form only.
  bool force_inputs = true;
  std::vector<DenseLayer> layers;   // hidden layers then the output layer (num_features() → … → 12)
  Normalization norm;
  double t_min = 0.0;               // s, smallest window length T in the training pairs
  double t_max = 0.0;               // s, largest T; physics collocation covers [0, t_max]
  std::array<double, 2> payload_mass_range{};  // kg, [min, max] of m̂_p in training
  std::array<double, 6> payload_p_range{};     // rad/s², [min x, y, z, max x, y, z] of p̂ (world)
  dynamics::SrbParams srb;          // the physics of the physics loss: the robot's SRB …
  dynamics::PayloadPhysics payload; // … and how the payload enters it (absent in a file: paper)
  // m, the height (torso frame) of the identified payload CoM of the training pairs: the
  // offset OPI reports has this z (not identifiable; ident offset_z). A residual model with the
  // composite payload takes r̂_p at this height (mpc::PinnPredictor).
  double payload_offset_z = 0.0;
  TrainingRecord training;

  // Checks dimensions, finiteness and positivity; throws InputError(source, field, …).
  void validate(const std::string& source) const;
  int hidden_layers() const { return static_cast<int>(layers.size()) - 1; }
  int hidden_width() const { return layers.empty() ? 0 : layers.front().rows; }
  int num_features() const { return contact_inputs ? kMaxFeatures : kNumFeatures; }
};

// Reads and validates a model file. Throws InputError naming the file and the object for a
// missing file, another format or version, a wrong input/output layout or bad values.
ModelFile read_model_file(const std::string& path);

// Writes the model atomically (temporary file + rename). Validates first (InputError).
void write_model_file(const std::string& path, const ModelFile& model);
// Writes the model to `file` itself, no rename (a writer of common/file_util.hpp
// write_files_atomic_with, which renames it with the files written beside it). Validates first.
void write_model_to(const std::string& file, const ModelFile& model);

}  // namespace pinnpc::pinn
