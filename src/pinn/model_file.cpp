#include "pinn/model_file.hpp"

#include <cmath>
#include <sstream>

#include "common/error.hpp"
#include "common/file_util.hpp"
#include "pinn/h5.hpp"

namespace pinnpc::pinn {

const char* activation_name(Activation a) {
  switch (a) {
    case Activation::relu: return "relu";
    case Activation::tanh: return "tanh";
    case Activation::silu: return "silu";
  }
  return "relu";
}

bool parse_activation(const std::string& name, Activation& out) {
  for (Activation a : {Activation::relu, Activation::tanh, Activation::silu}) {
    if (name == activation_name(a)) {
      out = a;
      return true;
    }
  }
  return false;
}

const char* model_form_name(ModelForm f) { return f == ModelForm::residual ? "residual" : "direct"; }

bool parse_model_form(const std::string& name, ModelForm& out) {
  if (name == "direct") {
    out = ModelForm::direct;
  } else if (name == "residual") {
    out = ModelForm::residual;
  } else {
    return false;
  }
  return true;
}

namespace {

bool all_finite(const std::vector<double>& v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

void check_vector(const std::string& source, const std::string& field, const std::vector<double>& v,
                  std::size_t n, bool positive) {
  if (v.size() != n)
    throw InputError(source, field, "expected " + std::to_string(n) + " values, got " + std::to_string(v.size()));
  if (!all_finite(v)) throw InputError(source, field, "expected finite values, got a non-finite one");
  if (positive)
    for (double x : v)
      if (!(x > 0.0)) throw InputError(source, field, "expected values > 0, got " + std::to_string(x));
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, ',')) out.push_back(cur);
  return out;
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? "," : "") + names[i];
  return s;
}

}  // namespace

void ModelFile::validate(const std::string& source) const {
  if (version < kModelFormatOldestVersion || version > kModelFormatVersion)
    throw InputError(source, "version",
                     "expected " + std::to_string(kModelFormatOldestVersion) + " … " + std::to_string(kModelFormatVersion) +
                         ", got " + std::to_string(version));
  if (version < 2 && (form != ModelForm::direct || contact_inputs || !force_inputs))
    throw InputError(source, "version", "expected 2 for a model with options (form, contact inputs), got " +
                                            std::to_string(version));
  if (layers.size() < 2)
    throw InputError(source, "network",
                     "expected at least one hidden layer and the output layer, got " + std::to_string(layers.size()) +
                         " layers");
  const int n_in = num_features();
  int in = n_in;
  for (std::size_t l = 0; l < layers.size(); ++l) {
    const DenseLayer& L = layers[l];
    const std::string f = "network/W" + std::to_string(l);
    const int want_rows = l + 1 == layers.size() ? kNumOutputs : L.rows;
    if (L.cols != in || L.rows != want_rows || L.rows < 1)
      throw InputError(source, f,
                       "expected " + std::to_string(want_rows) + "×" + std::to_string(in) + ", got " +
                           std::to_string(L.rows) + "×" + std::to_string(L.cols));
    if (L.W.size() != static_cast<std::size_t>(L.rows) * L.cols || !all_finite(L.W))
      throw InputError(source, f, "expected " + std::to_string(L.rows * L.cols) + " finite values");
    check_vector(source, "network/b" + std::to_string(l), L.b, L.rows, false);
    in = L.rows;
  }
  if (!force_inputs) {
    if (form != ModelForm::residual)
      throw InputError(source, "force_inputs", "expected 1 (force inputs) for the direct form, got 0");
    const DenseLayer& L0 = layers.front();
    for (int r = 0; r < L0.rows; ++r)
      for (int c = feat::F; c < feat::F + 12; ++c)
        if (L0.W[static_cast<std::size_t>(r) * L0.cols + c] != 0.0)
          throw InputError(source, "network/W0", "expected zero columns on the force features (force_inputs 0), got " +
                                                     std::to_string(L0.W[static_cast<std::size_t>(r) * L0.cols + c]));
  }
  check_vector(source, "normalization/input_mean", norm.input_mean, n_in, false);
  check_vector(source, "normalization/input_std", norm.input_std, n_in, true);
  check_vector(source, "normalization/output_mean", norm.output_mean, kNumOutputs, false);
  check_vector(source, "normalization/output_std", norm.output_std, kNumOutputs, true);
  check_vector(source, "normalization/data_scale", norm.data_scale, kNumOutputs, true);
  if (!(std::isfinite(t_min) && std::isfinite(t_max) && t_min >= 0.0 && t_max > 0.0 && t_min <= t_max))
    throw InputError(source, "t_max",
                     "expected 0 <= t_min <= t_max, t_max > 0, got t_min " + std::to_string(t_min) + ", t_max " +
                         std::to_string(t_max));
  if (!(payload_mass_range[0] <= payload_mass_range[1]) || !std::isfinite(payload_mass_range[0]) ||
      !std::isfinite(payload_mass_range[1]))
    throw InputError(source, "payload_mass_range", "expected finite [min, max] with min <= max");
  for (int i = 0; i < 3; ++i)
    if (!(payload_p_range[i] <= payload_p_range[3 + i]) || !std::isfinite(payload_p_range[i]) ||
        !std::isfinite(payload_p_range[3 + i]))
      throw InputError(source, "payload_p_range", "expected finite [min xyz, max xyz] with min <= max");
  if (!(std::isfinite(payload_offset_z) && std::abs(payload_offset_z) <= 1.0))
    throw InputError(source, "srb/payload_offset_z", "expected a height within ±1 m, got " + std::to_string(payload_offset_z));
  srb.validate(source + ": srb");
  payload.validate(source + ": srb/payload");
  if (!training.history_columns.empty() && training.history.size() % training.history_columns.size() != 0)
    throw InputError(source, "training/history", "expected a whole number of rows");
}

namespace {

// The root attributes: format and version, form and inputs, activation, the feature and output
// names, the t and payload ranges.
void read_root_attributes(const h5::Group& f, ModelFile& m) {
  const std::string format = f.attr_string("format");
  if (format != kModelFormatName)
    f.fail("", "expected attribute format = '" + std::string(kModelFormatName) + "', got '" + format + "'");
  m.version = f.attr_int("version");
  if (m.version < kModelFormatOldestVersion || m.version > kModelFormatVersion)
    f.fail("", "expected attribute version = " + std::to_string(kModelFormatOldestVersion) + " … " +
                   std::to_string(kModelFormatVersion) + ", got " + std::to_string(m.version));
  if (m.version >= 2) {
    const std::string form = f.attr_string("form");
    if (!parse_model_form(form, m.form)) f.fail("", "expected attribute form = direct | residual, got '" + form + "'");
    m.contact_inputs = f.attr_int("contact_inputs") != 0;
    if (f.has_attr("force_inputs")) m.force_inputs = f.attr_int("force_inputs") != 0;
  }
  const std::string act = f.attr_string("activation");
  if (!parse_activation(act, m.activation))
    f.fail("", "expected attribute activation = relu | tanh | silu, got '" + act + "'");
  const std::string inputs = f.attr_string("input_names");
  if (inputs != feature_names(m.contact_inputs))
    f.fail("", "expected attribute input_names = '" + feature_names(m.contact_inputs) + "', got '" + inputs + "'");
  const std::string outputs = f.attr_string("output_names");
  if (outputs != join_names(kOutputNames))
    f.fail("", "expected attribute output_names = '" + join_names(kOutputNames) + "', got '" + outputs + "'");
  m.t_min = f.attr_double("t_min");
  m.t_max = f.attr_double("t_max");
  const auto mr = f.attr_doubles("payload_mass_range");
  const auto pr = f.attr_doubles("payload_p_range");
  if (mr.size() != 2) f.fail("", "expected attribute payload_mass_range with 2 values, got " + std::to_string(mr.size()));
  if (pr.size() != 6) f.fail("", "expected attribute payload_p_range with 6 values, got " + std::to_string(pr.size()));
  std::copy(mr.begin(), mr.end(), m.payload_mass_range.begin());
  std::copy(pr.begin(), pr.end(), m.payload_p_range.begin());
}

// /network's layers (with the root's shape attributes checked against them) and /normalization.
void read_network(const h5::Group& f, ModelFile& m) {
  const auto net = f.open_group("network");
  const std::int64_t n_layers = net.attr_int("layers");
  if (n_layers < 2 || n_layers > 64) net.fail("", "expected attribute layers in [2, 64], got " + std::to_string(n_layers));
  for (std::int64_t l = 0; l < n_layers; ++l) {
    DenseLayer L;
    std::size_t r = 0, c = 0;
    L.W = net.read_matrix("W" + std::to_string(l), r, c);
    L.rows = static_cast<int>(r);
    L.cols = static_cast<int>(c);
    L.b = net.read_vector("b" + std::to_string(l));
    m.layers.push_back(std::move(L));
  }
  // The shape attributes (for h5py readers) must be the weights' own.
  if (f.has_attr("hidden_layers") && f.attr_int("hidden_layers") != static_cast<std::int64_t>(m.layers.size()) - 1)
    f.fail("", "expected attribute hidden_layers = " + std::to_string(m.layers.size() - 1) +
                   " (the weights' hidden layers), got " + std::to_string(f.attr_int("hidden_layers")));
  if (f.has_attr("hidden_width") && f.attr_int("hidden_width") != m.layers.front().rows)
    f.fail("", "expected attribute hidden_width = " + std::to_string(m.layers.front().rows) +
                   " (the rows of network/W0), got " + std::to_string(f.attr_int("hidden_width")));
  const auto nrm = f.open_group("normalization");
  m.norm.input_mean = nrm.read_vector("input_mean");
  m.norm.input_std = nrm.read_vector("input_std");
  m.norm.output_mean = nrm.read_vector("output_mean");
  m.norm.output_std = nrm.read_vector("output_std");
  m.norm.data_scale = nrm.read_vector("data_scale");
}

// /srb: the SRB parameters and the payload physics (absent in a file: paper).
void read_srb(const h5::Group& srb, ModelFile& m) {
  m.srb.mass = srb.attr_double("mass");
  const auto I = srb.attr_doubles("inertia_B");
  const auto c = srb.attr_doubles("com_B");
  if (I.size() != 9) srb.fail("", "expected attribute inertia_B with 9 values, got " + std::to_string(I.size()));
  if (c.size() != 3) srb.fail("", "expected attribute com_B with 3 values, got " + std::to_string(c.size()));
  for (int i = 0; i < 9; ++i) m.srb.inertia_B(i / 3, i % 3) = I[i];
  m.srb.com_B = Vec3(c[0], c[1], c[2]);
  m.srb.gravity = srb.attr_double("gravity");
  m.srb.gyroscopic = srb.attr_int("gyroscopic") != 0;
  if (srb.has_attr("payload_model")) {
    const std::string pm = srb.attr_string("payload_model");
    if (!dynamics::parse_payload_model(pm, m.payload.model))
      srb.fail("payload_model", "expected paper or composite, got '" + pm + "'");
    const auto K = srb.attr_doubles("payload_inertia_per_kg");
    if (K.size() != 9)
      srb.fail("payload_inertia_per_kg", "expected 9 values, got " + std::to_string(K.size()));
    for (int i = 0; i < 9; ++i) m.payload.inertia_per_kg(i / 3, i % 3) = K[i];
  }
  if (srb.has_attr("payload_offset_z")) m.payload_offset_z = srb.attr_double("payload_offset_z");
}

// /training: the record of the training run.
void read_training(const h5::Group& tr, TrainingRecord& t) {
  t.config_yaml = tr.attr_string("config_yaml");
  t.data_source = tr.attr_string("data_source");
  t.physics_weight = tr.attr_double("physics_weight");
  t.epochs_adam = tr.attr_int("epochs_adam");
  t.iterations_lbfgs = tr.attr_int("iterations_lbfgs");
  t.best_epoch = tr.attr_int("best_epoch");
  t.seconds = tr.attr_double("seconds");
  t.train_pairs = tr.attr_int("train_pairs");
  t.val_pairs = tr.attr_int("val_pairs");
  t.losses.train_data = tr.attr_double("loss_train_data");
  t.losses.train_physics = tr.attr_double("loss_train_physics");
  t.losses.train_total = tr.attr_double("loss_train_total");
  t.losses.val_data = tr.attr_double("loss_val_data");
  t.losses.val_physics = tr.attr_double("loss_val_physics");
  t.losses.val_total = tr.attr_double("loss_val_total");
  t.history_columns = split(tr.attr_string("history_columns"));
  std::size_t hr = 0, hc = 0;
  t.history = tr.read_matrix("history", hr, hc);
  if (hr > 0 && hc != t.history_columns.size())
    tr.fail("history", "expected " + std::to_string(t.history_columns.size()) + " columns, got " + std::to_string(hc));
}

}  // namespace

ModelFile read_model_file(const std::string& path) {
  auto f = h5::File::open(path);
  ModelFile m;
  read_root_attributes(f, m);
  read_network(f, m);
  read_srb(f.open_group("srb"), m);
  read_training(f.open_group("training"), m.training);
  m.validate(path);
  return m;
}

void write_model_file(const std::string& path, const ModelFile& m) {
  m.validate(path);
  write_atomic_with(path, [&](const std::filesystem::path& tmp) { write_model_to(tmp.string(), m); });
}

void write_model_to(const std::string& file, const ModelFile& m) {
  m.validate(file);
  {
    auto f = h5::File::create(file);
    f.set_attr("format", std::string(kModelFormatName));
    f.set_attr("version", m.version);
    f.set_attr("activation", std::string(activation_name(m.activation)));
    f.set_attr("form", std::string(model_form_name(m.form)));
    f.set_attr("contact_inputs", std::int64_t{m.contact_inputs ? 1 : 0});
    f.set_attr("force_inputs", std::int64_t{m.force_inputs ? 1 : 0});
    f.set_attr("input_names", feature_names(m.contact_inputs));
    f.set_attr("output_names", join_names(kOutputNames));
    f.set_attr("hidden_layers", std::int64_t{m.hidden_layers()});
    f.set_attr("hidden_width", std::int64_t{m.hidden_width()});
    f.set_attr("t_min", m.t_min);
    f.set_attr("t_max", m.t_max);
    f.set_attr("payload_mass_range", std::vector<double>(m.payload_mass_range.begin(), m.payload_mass_range.end()));
    f.set_attr("payload_p_range", std::vector<double>(m.payload_p_range.begin(), m.payload_p_range.end()));

    const auto net = f.create_group("network");
    net.set_attr("layers", static_cast<std::int64_t>(m.layers.size()));
    for (std::size_t l = 0; l < m.layers.size(); ++l) {
      const DenseLayer& L = m.layers[l];
      net.write_matrix("W" + std::to_string(l), L.W.data(), L.rows, L.cols);
      net.write_vector("b" + std::to_string(l), L.b);
    }
    const auto nrm = f.create_group("normalization");
    nrm.write_vector("input_mean", m.norm.input_mean);
    nrm.write_vector("input_std", m.norm.input_std);
    nrm.write_vector("output_mean", m.norm.output_mean);
    nrm.write_vector("output_std", m.norm.output_std);
    nrm.write_vector("data_scale", m.norm.data_scale);

    const auto srb = f.create_group("srb");
    srb.set_attr("mass", m.srb.mass);
    std::vector<double> I(9);
    for (int i = 0; i < 9; ++i) I[i] = m.srb.inertia_B(i / 3, i % 3);
    srb.set_attr("inertia_B", I);
    srb.set_attr("com_B", std::vector<double>{m.srb.com_B.x(), m.srb.com_B.y(), m.srb.com_B.z()});
    srb.set_attr("gravity", m.srb.gravity);
    srb.set_attr("gyroscopic", std::int64_t{m.srb.gyroscopic ? 1 : 0});
    srb.set_attr("payload_model", std::string(dynamics::to_string(m.payload.model)));
    std::vector<double> K(9);
    for (int i = 0; i < 9; ++i) K[i] = m.payload.inertia_per_kg(i / 3, i % 3);
    srb.set_attr("payload_inertia_per_kg", K);
    srb.set_attr("payload_offset_z", m.payload_offset_z);

    const auto tr = f.create_group("training");
    const TrainingRecord& t = m.training;
    tr.set_attr("config_yaml", t.config_yaml);
    tr.set_attr("data_source", t.data_source);
    tr.set_attr("physics_weight", t.physics_weight);
    tr.set_attr("epochs_adam", t.epochs_adam);
    tr.set_attr("iterations_lbfgs", t.iterations_lbfgs);
    tr.set_attr("best_epoch", t.best_epoch);
    tr.set_attr("seconds", t.seconds);
    tr.set_attr("train_pairs", t.train_pairs);
    tr.set_attr("val_pairs", t.val_pairs);
    tr.set_attr("loss_train_data", t.losses.train_data);
    tr.set_attr("loss_train_physics", t.losses.train_physics);
    tr.set_attr("loss_train_total", t.losses.train_total);
    tr.set_attr("loss_val_data", t.losses.val_data);
    tr.set_attr("loss_val_physics", t.losses.val_physics);
    tr.set_attr("loss_val_total", t.losses.val_total);
    tr.set_attr("history_columns", joined(t.history_columns));
    const std::size_t cols = t.history_columns.size();
    tr.write_matrix("history", t.history.data(), cols ? t.history.size() / cols : 0, cols);
    f.close();
  }
}

}  // namespace pinnpc::pinn
