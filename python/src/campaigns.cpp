// _pinnpc: the campaign engine (experiments::reproduce, experiments::run_trials) as `pinnpc
// reproduce` and `pinnpc trials` call it. Their runs are child processes of the CLI (`cli`, the
// build's pinnpc: python/pinnpc/_paths.py), so a campaign from Python gives the same files as
// from the CLI; the progress line goes to stderr as the CLI's does. The GIL is released while
// the campaign runs.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <string>

#include "bindings.hpp"
#include "common/error.hpp"
#include "common/file_util.hpp"
#include "common/shard.hpp"
#include "experiments/campaigns/reproduce.hpp"
#include "experiments/campaigns/trials.hpp"

namespace py = pybind11;

namespace pinnpc::python {

namespace {
namespace fs = std::filesystem;

// A file of the checkout, as given or under the source tree this was built from.
std::string repo_file(const std::string& path) { return checkout_file(path, PINNPC_SOURCE_DIR); }
}  // namespace

void bind_campaigns(py::module_& m) {
  m.def("run_trials", [](const std::string& config, const std::string& out, int jobs, const std::string& shard,
                         bool progress, const std::string& cli) {
    if (config.empty()) throw InputError("", "config", "expected a trials config file, got none");
    if (out.empty()) throw InputError("", "out", "expected an output directory, got none");
    experiments::TrialsOptions o;
    o.config = config;
    o.out = out;
    o.jobs = jobs;
    o.shard = parse_shard(shard);
    o.pinnpc = cli;
    o.progress = progress;
    py::gil_scoped_release release;
    return experiments::run_trials(o);
  }, py::arg("config"), py::arg("out"), py::arg("jobs"), py::arg("shard"), py::arg("progress"), py::arg("cli"));
  m.def("reproduce", [](const std::string& config, const std::string& out, int jobs, const std::string& shard,
                        int seeds, const std::string& model, bool progress, const std::string& cli,
                        const std::string& command) {
    if (out.empty()) throw InputError("", "out", "expected an output directory, got none");
    experiments::ReproduceOptions o;
    o.config = repo_file(config);
    o.out = out;
    o.jobs = jobs;
    o.shard = parse_shard(shard);
    o.seeds = seeds;
    o.model = model;
    o.default_model = repo_file("models/pinn/kirin-default.h5");
    o.pinnpc = cli;
    o.tools.script = repo_file("scripts/reproduce_report.py");
    o.tools.command = command;
    o.tools.progress = progress;
    py::gil_scoped_release release;
    return experiments::reproduce(o);
  }, py::arg("config"), py::arg("out"), py::arg("jobs"), py::arg("shard"), py::arg("seeds"), py::arg("model"),
        py::arg("progress"), py::arg("cli"), py::arg("command"));
}

}  // namespace pinnpc::python
