// The _hps extension module: the engine's scenarios, studies and results for
// the pure-Python package hps (tools/python/hps/), which makes xarray
// datasets of them.

#include "hps/io/scenario_error.hpp"
#include "hps/invalid_setting.hpp"
#include "hps/version.hpp"
#include "tools/python/bindings.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_hps, m) {
  m.doc() = "hps engine bindings (use the hps package)";
  m.attr("__version__") = std::string(hps::version());
  hps::python::bind_scenario(m);
  hps::python::bind_result(m);
  hps::python::bind_run(m);
  hps::python::bind_risk(m);
  // A scenario error becomes hps.ScenarioError (a ValueError) with the
  // file, line, column and key as attributes; a bad setting a ValueError.
  py::register_exception_translator([](std::exception_ptr error) {
    try {
      if (error) std::rethrow_exception(error);
    } catch (const hps::io::ScenarioError& e) {
      const py::object type = py::module_::import("hps._errors").attr("ScenarioError");
      const py::object value = type(e.what(), e.file(), e.line(), e.column(), e.key(), e.expectation());
      PyErr_SetObject(type.ptr(), value.ptr());
    } catch (const hps::InvalidSetting& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
}
