// The `_pinnpc` extension module: the bound parts (bindings.hpp) and the translation of the
// library's errors into Python exceptions carrying the message the CLI prints (docs/python.md
// "Errors"): pinnpc::InputError → pinnpc.InputError (a ValueError; str(e) is the CLI's line
// without its "error: " prefix, e.file and e.field the file and the field), pinnpc::WriteError →
// OSError, any other std::exception → RuntimeError (pybind11's default), message made printable.
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "common/error.hpp"
#include "common/file_util.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_pinnpc, m) {
  m.doc() = "pinnpc's C++ libraries (docs/python.md); use the pinnpc package, which wraps this";
  // The module's attribute holds the class; the translator refers to it by handle.
  static py::handle input_error = py::exception<pinnpc::InputError>(m, "InputError", PyExc_ValueError).release();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const pinnpc::InputError& e) {
      py::object err = py::reinterpret_borrow<py::object>(input_error)(e.what());
      err.attr("file") = e.file();
      err.attr("field") = e.field();
      PyErr_SetObject(input_error.ptr(), err.ptr());
    } catch (const pinnpc::WriteError& e) {
      PyErr_SetString(PyExc_OSError, pinnpc::printable(e.what()).c_str());
    }
  });
  auto qp = m.def_submodule("qp", "the QP solver (src/qp)");
  pinnpc::python::bind_qp(qp);
  pinnpc::python::bind_run(m);
  pinnpc::python::bind_sim(m);
  auto pinn = m.def_submodule("pinn", "the PINN model (src/pinn)");
  pinnpc::python::bind_pinn(pinn);
  pinnpc::python::bind_campaigns(m);
}
