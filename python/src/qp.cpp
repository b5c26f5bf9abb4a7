// _pinnpc.qp: the QP solver (src/qp/solver.hpp) as it is — Settings, Solver (setup, solve,
// updates, warm start) and Result — and the QPS reader; pinnpc.qp (python/pinnpc/qp.py) builds
// OSQP's Python interface on it. Matrices cross as scipy.sparse (pybind11's Eigen caster: CSC,
// int32 indices), vectors as numpy arrays (copied into the solver's own storage).
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>

#include "bindings.hpp"
#include "qp/qps_reader.hpp"
#include "qp/solver.hpp"

namespace py = pybind11;

namespace pinnpc::python {

namespace {

void bind_settings(py::module_& m) {
  using qp::Settings;
  py::class_<Settings> s(m, "Settings", "qp::Settings (src/qp/settings.hpp): one field per solver setting");
  s.def(py::init<>()).def("validate", &Settings::validate);
#define PINNPC_SETTING(name) s.def_readwrite(#name, &Settings::name)
  PINNPC_SETTING(rho);
  PINNPC_SETTING(sigma);
  PINNPC_SETTING(alpha);
  PINNPC_SETTING(rho_min);
  PINNPC_SETTING(rho_max);
  PINNPC_SETTING(rho_eq_over_rho_ineq);
  PINNPC_SETTING(scaling);
  PINNPC_SETTING(adaptive_rho);
  PINNPC_SETTING(adaptive_rho_interval);
  PINNPC_SETTING(adaptive_rho_tolerance);
  PINNPC_SETTING(equilibrate_interval);
  PINNPC_SETTING(max_iter);
  PINNPC_SETTING(eps_abs);
  PINNPC_SETTING(eps_rel);
  PINNPC_SETTING(eps_prim_inf);
  PINNPC_SETTING(eps_dual_inf);
  PINNPC_SETTING(scaled_termination);
  PINNPC_SETTING(check_dualgap);
  PINNPC_SETTING(check_termination);
  PINNPC_SETTING(check_termination_from);
  PINNPC_SETTING(warm_start);
  PINNPC_SETTING(polish);
  PINNPC_SETTING(delta);
  PINNPC_SETTING(polish_refine_iter);
  PINNPC_SETTING(time_limit);
#undef PINNPC_SETTING
}

void bind_result(py::module_& m) {
  using qp::Result;
  py::class_<Result>(m, "Result", "qp::Result (src/qp/settings.hpp), a copy of the solver's")
      .def_property_readonly("status", [](const Result& r) { return std::string(qp::status_name(r.status)); })
      .def_readonly("x", &Result::x)
      .def_readonly("y", &Result::y)
      .def_readonly("z", &Result::z)
      .def_readonly("prim_inf_cert", &Result::prim_inf_cert)
      .def_readonly("dual_inf_cert", &Result::dual_inf_cert)
      .def_readonly("obj_val", &Result::objective)
      .def_readonly("duality_gap", &Result::duality_gap)
      .def_readonly("iter", &Result::iterations)
      .def_readonly("rho_updates", &Result::rho_updates)
      .def_readonly("factorizations", &Result::factorizations)
      .def_readonly("rho", &Result::rho)
      .def_readonly("prim_res", &Result::prim_res)
      .def_readonly("dual_res", &Result::dual_res)
      .def_readonly("polished", &Result::polished)
      .def_readonly("setup_ms", &Result::setup_ms)
      .def_readonly("update_ms", &Result::update_ms)
      .def_readonly("solve_ms", &Result::solve_ms)
      .def_readonly("polish_ms", &Result::polish_ms);
}

// An update's outcome as the Python interface reports it: nothing when ok, else ValueError.
void check_update(qp::UpdateStatus st, const char* what) {
  if (st != qp::UpdateStatus::ok)
    throw py::value_error(std::string(what) + ": expected the dimensions, pattern and values of setup, got " +
                          std::string(qp::update_status_name(st)));
}

void bind_solver(py::module_& m) {
  using qp::Solver;
  using V = Eigen::VectorXd;
  py::class_<Solver>(m, "Solver", "qp::Solver (src/qp/solver.hpp): setup once, then updates and solves")
      .def(py::init<>())
      .def("setup", &Solver::setup, py::arg("P"), py::arg("q"), py::arg("A"), py::arg("l"), py::arg("u"),
           py::arg("settings") = qp::Settings{})
      .def("solve", [](Solver& s) { return qp::Result(s.solve()); })
      .def("update_q", [](Solver& s, const V& q) { check_update(s.update_q(q), "update q"); })
      .def("update_bounds",
           [](Solver& s, const V& l, const V& u) { check_update(s.update_bounds(l, u), "update l, u"); })
      .def("update_P_values",
           [](Solver& s, const qp::SparseMatrix& P) { check_update(s.update_P_values(P), "update P"); })
      .def("update_A_values",
           [](Solver& s, const qp::SparseMatrix& A) { check_update(s.update_A_values(A), "update A"); })
      .def("update_P_A_values", [](Solver& s, const qp::SparseMatrix& P,
                                   const qp::SparseMatrix& A) { check_update(s.update_P_A_values(P, A), "update P, A"); })
      .def("warm_start", [](Solver& s, const V& x, const V& y) { check_update(s.warm_start(x, y), "warm start"); })
      .def("cold_start", &Solver::cold_start)
      .def("update_settings", &Solver::update_settings)
      .def_property_readonly("settings", &Solver::settings)
      .def_property_readonly("n", &Solver::n)
      .def_property_readonly("m", &Solver::m)
      .def_property_readonly("rho", &Solver::rho)
      .def_property_readonly("is_set_up", &Solver::is_set_up);
}

}  // namespace

void bind_qp(py::module_& m) {
  bind_settings(m);
  bind_result(m);
  bind_solver(m);
  // A QPS file in the solver's form (qp::to_qp_data): P, q, A, l, u and the objective constant.
  m.def("read_qps", [](const std::string& path) {
    const qp::QpsProblem p = qp::read_qps(path);
    const qp::QpData d = qp::to_qp_data(p);
    py::dict out;
    out["name"] = p.name;
    out["P"] = d.P;
    out["q"] = d.q;
    out["A"] = d.A;
    out["l"] = d.l;
    out["u"] = d.u;
    out["objective_constant"] = d.objective_constant;
    return out;
  }, py::arg("path"));
}

}  // namespace pinnpc::python
