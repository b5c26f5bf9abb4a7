// _pinnpc.pinn: the PINN's inference kernel (pinn::PinnModel: predictions and their Jacobians,
// batched over points here) and the model file (pinn::ModelFile, read_model_file /
// write_model_file): what pinnpc.pinn (python/pinnpc/pinn.py) loads and what its PyTorch export
// writes. A model file crosses as a dict of numpy arrays and scalars ("Model file" in
// docs/python.md); writing validates it first (ModelFile::validate: the layout, dimensions,
// finiteness) and is atomic.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "bindings.hpp"
#include "common/error.hpp"
#include "pinn/dataset.hpp"
#include "pinn/model_file.hpp"
#include "pinn/pinn_model.hpp"

namespace py = pybind11;

namespace pinnpc::python {

namespace {

using RowMatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Arr = py::array_t<double, py::array::c_style | py::array::forcecast>;

// The batch arguments of a prediction: n points, (n, 12) x0, u, r_c, (n,) T, (n, 4) w, optional
// (n, 4) stance flags and (n, 3) r_p_B. A single point may be given with 1-D arrays and a scalar T.
struct Batch {
  Arr x0, u, r_c, w, T, stance, r_p;
  py::ssize_t n = 0;
  const double* row(const Arr& a, py::ssize_t i, int width) const { return a.data() + i * width; }
};

py::ssize_t rows_of(const Arr& a, int width, const char* name) {
  const py::ssize_t size = a.size();
  if (size % width != 0 || size == 0)
    throw InputError("", name, "expected an array of (n, " + std::to_string(width) + ") values, got " +
                                   std::to_string(size) + " values");
  return size / width;
}

Batch make_batch(const Arr& x0, const Arr& u, const Arr& r_c, const Arr& T, const Arr& w, const py::object& stance,
                 const py::object& r_p) {
  Batch b{x0, u, r_c, w, T, {}, {}, 0};
  b.n = rows_of(x0, 12, "x0");
  if (rows_of(u, 12, "u") != b.n || rows_of(r_c, 12, "r_c") != b.n || rows_of(w, 4, "w") != b.n)
    throw InputError("", "u, r_c, w", "expected as many points as x0 (" + std::to_string(b.n) + ")");
  if (T.size() != 1 && T.size() != b.n)
    throw InputError("", "T", "expected one T or one per point (" + std::to_string(b.n) + "), got " + std::to_string(T.size()));
  if (!stance.is_none()) {
    b.stance = stance.cast<Arr>();
    if (rows_of(b.stance, 4, "stance") != b.n) throw InputError("", "stance", "expected (n, 4) flags");
  }
  if (!r_p.is_none()) {
    b.r_p = r_p.cast<Arr>();
    if (rows_of(b.r_p, 3, "r_p_B") != b.n) throw InputError("", "r_p_B", "expected (n, 3) offsets");
  }
  return b;
}

pinn::StepContext context(const Batch& b, py::ssize_t i) {
  pinn::StepContext ctx;
  if (b.stance.size())
    for (int l = 0; l < kNumLegs; ++l) ctx.stance[l] = b.row(b.stance, i, 4)[l] != 0.0;
  if (b.r_p.size()) ctx.r_p_B = Eigen::Map<const Vec3>(b.row(b.r_p, i, 3));
  return ctx;
}

double T_of(const Batch& b, py::ssize_t i) { return b.T.data()[b.T.size() == 1 ? 0 : i]; }

// x (n, 12) and, with jacobians, A and B (n, 12, 12) row-major ∂x/∂x₀, ∂x/∂u.
py::tuple predict_batch(const pinn::PinnModel& model, const Batch& b, bool jacobians) {
  RowMatX x(b.n, 12), A(jacobians ? b.n * 12 : 0, 12), B(jacobians ? b.n * 12 : 0, 12);
  {
    py::gil_scoped_release release;
    pinn::PinnWorkspace ws(model);
    pinn::PinnJacobians J;
    for (py::ssize_t i = 0; i < b.n; ++i) {
      const State x0 = Eigen::Map<const State>(b.row(b.x0, i, 12));
      const Input u = Eigen::Map<const Input>(b.row(b.u, i, 12));
      const FootVecs r_c = Eigen::Map<const FootVecs>(b.row(b.r_c, i, 12));
      const dynamics::Payload w = Eigen::Map<const dynamics::Payload>(b.row(b.w, i, 4));
      const pinn::StepContext ctx = context(b, i);
      if (!jacobians) {
        x.row(i) = model.predict(ws, x0, u, r_c, T_of(b, i), w, ctx).transpose();
        continue;
      }
      x.row(i) = model.predict_jacobians(ws, x0, u, r_c, T_of(b, i), w, J, ctx).transpose();
      A.middleRows(i * 12, 12) = J.A;
      B.middleRows(i * 12, 12) = J.B;
    }
  }
  py::array xa = py::cast(x);
  if (!jacobians) return py::make_tuple(xa);
  py::array Aa = py::cast(A), Ba = py::cast(B);
  return py::make_tuple(xa, Aa.attr("reshape")(b.n, 12, 12), Ba.attr("reshape")(b.n, 12, 12));
}

RowMatX features_batch(const Batch& b) {
  RowMatX phi(b.n, pinn::kMaxFeatures);
  for (py::ssize_t i = 0; i < b.n; ++i)
    phi.row(i) = pinn::PinnModel::features(Eigen::Map<const State>(b.row(b.x0, i, 12)),
                                           Eigen::Map<const Input>(b.row(b.u, i, 12)),
                                           Eigen::Map<const FootVecs>(b.row(b.r_c, i, 12)), T_of(b, i),
                                           Eigen::Map<const dynamics::Payload>(b.row(b.w, i, 4)), context(b, i))
                     .transpose();
  return phi;
}

// A vector of n × width values as an (n, width) array (a copy: the pairs are read once).
py::array rows_array(const std::vector<double>& v, std::size_t n) {
  const auto width = static_cast<py::ssize_t>(n ? v.size() / n : 0);
  py::array_t<double> a({static_cast<py::ssize_t>(n), width});
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// The training pairs of a dataset file (pinn::read_pairs over every instance).
py::dict read_pairs(const std::string& path, const std::vector<int>& window_samples, int stride) {
  const pinn::DatasetReader reader(path);
  pinn::PairSettings s;
  s.window_samples = window_samples;
  s.stride = stride;
  s.validate();
  std::vector<std::int64_t> indices;
  for (const auto& summary : reader.summaries()) indices.push_back(summary.index);
  const pinn::TrainingPairs p = pinn::read_pairs(reader, indices, s);
  const std::size_t n = p.size();
  py::dict d;
  d["x0"] = rows_array(p.x0, n);
  d["u"] = rows_array(p.u, n);
  d["r_c"] = rows_array(p.r_c, n);
  d["T"] = rows_array(p.T, n).attr("reshape")(-1);
  d["w"] = rows_array(p.w, n);
  d["xT"] = rows_array(p.xT, n);
  if (!p.stance.empty()) d["stance"] = rows_array(p.stance, n);
  if (!p.r_p.empty()) d["r_p_B"] = rows_array(p.r_p, n);
  d["instance"] = std::vector<std::int64_t>(p.instance);
  return d;
}

}  // namespace

// pinn_file.cpp: the model file as a dict, both ways.
py::dict model_to_dict(const pinn::ModelFile& f);
pinn::ModelFile model_from_dict(const py::dict& d, const pinn::ModelFile& base);

void bind_pinn(py::module_& m) {
  using pinn::PinnModel;
  py::class_<PinnModel>(m, "PinnModel", "pinn::PinnModel (src/pinn/pinn_model.hpp): immutable, Eigen inference")
      .def_static("load", &PinnModel::load, py::arg("path"))
      .def_property_readonly("t_max", &PinnModel::t_max)
      .def_property_readonly("hidden_width", &PinnModel::hidden_width)
      .def_property_readonly("hidden_layers", &PinnModel::hidden_layers)
      .def_property_readonly("form", [](const PinnModel& p) { return std::string(pinn::model_form_name(p.form())); })
      .def_property_readonly("contact_inputs", &PinnModel::contact_inputs)
      .def_property_readonly("file", [](const PinnModel& p) { return model_to_dict(p.file()); })
      .def("predict", [](const PinnModel& p, const Arr& x0, const Arr& u, const Arr& r_c, const Arr& T, const Arr& w,
                         const py::object& stance, const py::object& r_p) {
        py::tuple out = predict_batch(p, make_batch(x0, u, r_c, T, w, stance, r_p), false);
        return py::object(out[0]);
      }, py::arg("x0"), py::arg("u"), py::arg("r_c"), py::arg("T"), py::arg("w"), py::arg("stance") = py::none(),
         py::arg("r_p_B") = py::none())
      .def("predict_jacobians", [](const PinnModel& p, const Arr& x0, const Arr& u, const Arr& r_c, const Arr& T,
                                   const Arr& w, const py::object& stance, const py::object& r_p) {
        return predict_batch(p, make_batch(x0, u, r_c, T, w, stance, r_p), true);
      }, py::arg("x0"), py::arg("u"), py::arg("r_c"), py::arg("T"), py::arg("w"), py::arg("stance") = py::none(),
         py::arg("r_p_B") = py::none());
  m.def("features", [](const Arr& x0, const Arr& u, const Arr& r_c, const Arr& T, const Arr& w,
                       const py::object& stance, int n_features) {
    const RowMatX phi = features_batch(make_batch(x0, u, r_c, T, w, stance, py::none()));
    return RowMatX(phi.leftCols(n_features));
  }, py::arg("x0"), py::arg("u"), py::arg("r_c"), py::arg("T"), py::arg("w"), py::arg("stance") = py::none(),
        py::arg("n_features") = pinn::kNumFeatures);
  m.attr("feature_names") = py::cast(pinn::feature_names(true));
  m.attr("num_features") = pinn::kNumFeatures;
  m.def("read_pairs", &read_pairs, py::arg("path"), py::arg("window_samples") = std::vector<int>{1, 2, 3},
        py::arg("stride") = 1, "the training pairs of a dataset file (pinn::read_pairs over every instance)");
  m.def("read_model_file", [](const std::string& path) { return model_to_dict(pinn::read_model_file(path)); },
        py::arg("path"));
  // Writes a model file: `base` (a model file, or "" for the defaults of pinn::ModelFile) with the
  // entries of `model` replacing its own; validated, atomic.
  m.def("write_model_file", [](const std::string& path, const py::dict& model, const std::string& base) {
    const pinn::ModelFile f = model_from_dict(model, base.empty() ? pinn::ModelFile{} : pinn::read_model_file(base));
    pinn::write_model_file(path, f);
  }, py::arg("path"), py::arg("model"), py::arg("base") = "");
}

}  // namespace pinnpc::python
