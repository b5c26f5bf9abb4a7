// _pinnpc: scenarios (experiments::Scenario from a file or a text) and one run
// (experiments::run_scenario, the function `pinnpc sim` calls) with its log in memory.
// pinnpc.run (python/pinnpc/__init__.py) wraps it; the log is handed to numpy without a copy.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>

#include "bindings.hpp"
#include "common/file_util.hpp"
#include "common/yaml_util.hpp"
#include "experiments/scenario/runner.hpp"
#include "experiments/scenario/scenario.hpp"

namespace py = pybind11;

namespace pinnpc::python {

namespace {

using experiments::Scenario;

void bind_scenario(py::module_& m) {
  py::class_<Scenario>(m, "Scenario", "experiments::Scenario: a parsed, validated scenario (docs/scenarios.md)")
      .def_readonly("file", &Scenario::file)
      .def_readonly("robot", &Scenario::robot)
      .def_readonly("duration", &Scenario::duration)
      .def_readonly("seed", &Scenario::seed)
      .def_readonly("estimator", &Scenario::estimator)
      .def_property_readonly("controller", [](const Scenario& s) { return s.controller.name; })
      .def_property_readonly("payload_mass_kg", [](const Scenario& s) { return s.payload.mass_kg; })
      .def_property_readonly("payload_com_offset_m", [](const Scenario& s) { return Vec3(s.payload.com_offset_B); })
      .def_property_readonly("reference_height_m", [](const Scenario& s) { return s.reference.height; })
      .def_property_readonly("gait", [](const Scenario& s) { return s.gait.type; });
  m.def("load_scenario", &experiments::load_scenario, py::arg("file"),
        "Reads and validates a scenario file (InputError naming the file and the key)");
  // A scenario from YAML (or JSON) text; `name` stands for the file in errors and relative paths
  // resolve against the working directory and then the folder of `name` and its parents.
  m.def("parse_scenario_text", [](const std::string& text, const std::string& name) {
    return experiments::parse_scenario(ConfigNode::from_string(text, name));
  }, py::arg("text"), py::arg("name"));
}

// A run's result kept alive as the base of the numpy view of its log.
struct RunHolder {
  experiments::RunResult result;
};

py::array log_view(const std::shared_ptr<RunHolder>& h) {
  const auto& log = h->result.log;
  const auto rows = static_cast<py::ssize_t>(log.size());
  const py::ssize_t cols = experiments::kLogColumns;
  const double* data = log.empty() ? nullptr : log.front().data();
  py::object base = py::cast(h);
  return py::array(py::dtype::of<double>(), {rows, cols},
                   {static_cast<py::ssize_t>(sizeof(experiments::LogRow)), static_cast<py::ssize_t>(sizeof(double))},
                   data, base);
}

}  // namespace

void bind_run(py::module_& m) {
  bind_scenario(m);
  py::class_<RunHolder, std::shared_ptr<RunHolder>>(m, "RunResult", "experiments::RunResult")
      .def_property_readonly("metrics_json", [](const RunHolder& h) { return h.result.metrics.dump(); })
      .def_property_readonly("fell", [](const RunHolder& h) { return h.result.fell; })
      .def_property_readonly("sim_time", [](const RunHolder& h) { return h.result.sim_time; })
      .def_property_readonly("wall_time", [](const RunHolder& h) { return h.result.wall_time; })
      .def_property_readonly("log", [](const std::shared_ptr<RunHolder>& h) { return log_view(h); });
  m.attr("log_columns") = py::cast(experiments::log_columns());
  // run_scenario as `pinnpc sim` calls it; out_dir "" writes nothing. The outputs are checked
  // first as the CLI checks them (common/file_util.hpp OutputCheck), the loop runs without the GIL.
  m.def("run_scenario", [](const Scenario& sc, const std::string& out_dir, double log_rate_hz,
                           const std::string& video_path, const std::string& record_qps_path) {
    experiments::RunOptions o;
    o.out_dir = out_dir;
    o.log_rate_hz = log_rate_hz;
    o.video_path = video_path;
    o.record_qps_path = record_qps_path;
    o.validate();
    OutputCheck check;
    check.input("robot", sc.robot);
    if (sc.file.size() && sc.file.front() != '<') check.input("scenario", sc.file);
    if (!out_dir.empty()) check.dir("out", out_dir, {"log.csv", "metrics.json"});
    if (!video_path.empty()) check.file("video", video_path);
    if (!record_qps_path.empty()) check.file("record_qps", record_qps_path);
    check.check();
    auto h = std::make_shared<RunHolder>();
    {
      py::gil_scoped_release release;
      h->result = experiments::run_scenario(sc, o);
    }
    return h;
  }, py::arg("scenario"), py::arg("out_dir") = "", py::arg("log_rate_hz") = 200.0, py::arg("video_path") = "",
        py::arg("record_qps_path") = "");
}

}  // namespace pinnpc::python
