#pragma once
// The parts of the `_pinnpc` extension (docs/python.md), one function per bound module, each
// defined in the file of its name. The extension binds the C++ libraries; the pure-Python
// package python/pinnpc/ builds the user-facing API (pinnpc.run, pinnpc.qp.solve, the env) on it.
#include <pybind11/pybind11.h>

namespace pinnpc::python {

void bind_qp(pybind11::module_& m);         // qp.cpp: qp::Settings, qp::Solver, the QPS reader
void bind_run(pybind11::module_& m);        // run.cpp: scenarios and run_scenario with its log
void bind_sim(pybind11::module_& m);        // sim.cpp: Simulator, measurements, controllers, the loop
void bind_pinn(pybind11::module_& m);       // pinn.cpp: PinnModel and the model file
void bind_campaigns(pybind11::module_& m);  // campaigns.cpp: reproduce and trials

}  // namespace pinnpc::python
