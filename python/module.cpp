// _facegraph: the compiled half of the `facegraph` Python package (python/facegraph/).
#include <pybind11/pybind11.h>

#include "core/error.hpp"
#include "graph/error.hpp"
#include "python/module_graph.hpp"

PYBIND11_MODULE(_facegraph, m) {
  namespace py = pybind11;
  m.doc() = "facegraph: facial retargeting with supplemental blendshapes (compiled module)";
  // Bad input (files, arrays, parameters, presets) is a ValueError naming what is wrong.
  static py::exception<fg::InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const fg::InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const fg::graph::PresetError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const fg::graph::EditError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    }
  });
  fg::python::bind_graph(m);
  fg::python::bind_values(m);
}
