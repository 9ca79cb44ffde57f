#include "python/bindings/python_errors.h"

#include "common/input_error.h"

namespace sage::python {

void BindErrors(pybind11::module_& m) {
  // Every module's bad-input error derives from InputError, so one translation covers scenarios,
  // plans, MJCF and the harness; a ValueError subclass, as Python code expects of bad arguments.
  pybind11::register_exception<InputError>(m, "InputError", PyExc_ValueError);
}

}  // namespace sage::python
