// The model file (pinn::ModelFile) as a Python dict, both ways (docs/python.md "Model file"):
//   layers: [(W (rows, cols), b (rows)), …] hidden layers then the output layer
//   activation: relu | tanh | silu;  form: direct | residual;  contact_inputs, force_inputs: bool
//   input_mean, input_std (37 | 41), output_mean, output_std, data_scale (12)
//   t_min, t_max (s), payload_mass_range (2, kg), payload_p_range (6, rad/s²), payload_offset_z (m)
//   training_config (YAML text), data_source, physics_weight
// and, read only: version, srb_mass_kg, payload_model. A dict for writing may hold any subset:
// the rest comes from the base file.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "common/error.hpp"
#include "pinn/model_file.hpp"

namespace py = pybind11;

namespace pinnpc::python {

namespace {
using RowMatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Arr = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::vector<double> values(const py::handle& h) {
  const Arr a = py::reinterpret_borrow<py::object>(h).cast<Arr>();
  return std::vector<double>(a.data(), a.data() + a.size());
}
}  // namespace

py::dict model_to_dict(const pinn::ModelFile& f) {
  py::dict d;
  py::list layers;
  for (const pinn::DenseLayer& L : f.layers)
    layers.append(py::make_tuple(RowMatX(Eigen::Map<const RowMatX>(L.W.data(), L.rows, L.cols)),
                                 Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(L.b.data(), L.rows))));
  d["layers"] = layers;
  d["version"] = f.version;
  d["activation"] = std::string(pinn::activation_name(f.activation));
  d["form"] = std::string(pinn::model_form_name(f.form));
  d["contact_inputs"] = f.contact_inputs;
  d["force_inputs"] = f.force_inputs;
  d["input_mean"] = f.norm.input_mean;
  d["input_std"] = f.norm.input_std;
  d["output_mean"] = f.norm.output_mean;
  d["output_std"] = f.norm.output_std;
  d["data_scale"] = f.norm.data_scale;
  d["t_min"] = f.t_min;
  d["t_max"] = f.t_max;
  d["payload_mass_range"] = f.payload_mass_range;
  d["payload_p_range"] = f.payload_p_range;
  d["payload_offset_z"] = f.payload_offset_z;
  d["training_config"] = f.training.config_yaml;
  d["data_source"] = f.training.data_source;
  d["physics_weight"] = f.training.physics_weight;
  d["srb_mass_kg"] = f.srb.mass;
  d["payload_model"] = std::string(dynamics::to_string(f.payload.model));
  return d;
}

namespace {

void set_layers(pinn::ModelFile& f, const py::handle& layers) {
  f.layers.clear();
  int l = 0;
  for (const py::handle item : layers) {
    const auto pair = py::reinterpret_borrow<py::tuple>(item);
    const std::string name = "layers[" + std::to_string(l++) + "]";
    if (pair.size() != 2) throw InputError("", name, "expected a pair (W, b)");
    const Arr W = pair[0].cast<Arr>();
    if (W.ndim() != 2) throw InputError("", name + ".W", "expected a 2-D array, got " + std::to_string(W.ndim()) + "-D");
    pinn::DenseLayer L;
    L.rows = static_cast<int>(W.shape(0));
    L.cols = static_cast<int>(W.shape(1));
    L.W.assign(W.data(), W.data() + W.size());
    L.b = values(pair[1]);
    f.layers.push_back(std::move(L));
  }
}

template <std::size_t N>
void set_array(std::array<double, N>& out, const py::handle& h, const std::string& name) {
  const std::vector<double> v = values(h);
  if (v.size() != N) throw InputError("", name, "expected " + std::to_string(N) + " values, got " + std::to_string(v.size()));
  std::copy(v.begin(), v.end(), out.begin());
}

}  // namespace

pinn::ModelFile model_from_dict(const py::dict& d, const pinn::ModelFile& base) {
  pinn::ModelFile f = base;
  f.version = pinn::kModelFormatVersion;
  for (const auto& [key_h, v] : d) {
    const std::string key = py::str(key_h);
    if (key == "layers") set_layers(f, v);
    else if (key == "activation") {
      if (!pinn::parse_activation(py::str(v), f.activation))
        throw InputError("", key, "expected relu, tanh or silu, got '" + std::string(py::str(v)) + "'");
    } else if (key == "form") {
      if (!pinn::parse_model_form(py::str(v), f.form))
        throw InputError("", key, "expected direct or residual, got '" + std::string(py::str(v)) + "'");
    } else if (key == "contact_inputs") f.contact_inputs = v.cast<bool>();
    else if (key == "force_inputs") f.force_inputs = v.cast<bool>();
    else if (key == "input_mean") f.norm.input_mean = values(v);
    else if (key == "input_std") f.norm.input_std = values(v);
    else if (key == "output_mean") f.norm.output_mean = values(v);
    else if (key == "output_std") f.norm.output_std = values(v);
    else if (key == "data_scale") f.norm.data_scale = values(v);
    else if (key == "t_min") f.t_min = v.cast<double>();
    else if (key == "t_max") f.t_max = v.cast<double>();
    else if (key == "payload_mass_range") set_array(f.payload_mass_range, v, key);
    else if (key == "payload_p_range") set_array(f.payload_p_range, v, key);
    else if (key == "payload_offset_z") f.payload_offset_z = v.cast<double>();
    else if (key == "training_config") f.training.config_yaml = py::str(v);
    else if (key == "data_source") f.training.data_source = py::str(v);
    else if (key == "physics_weight") f.training.physics_weight = v.cast<double>();
    else
      throw InputError("", key, "expected a model file entry (layers, activation, form, contact_inputs, force_inputs, "
                                "input_mean, input_std, output_mean, output_std, data_scale, t_min, t_max, "
                                "payload_mass_range, payload_p_range, payload_offset_z, training_config, data_source, "
                                "physics_weight), got '" + key + "'");
  }
  return f;
}

}  // namespace pinnpc::python
