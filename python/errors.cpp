// granflow's exception types as Python classes, so a caller can catch them
// as the Python errors they are: a bad option is a ValueError, a bad file
// an OSError. The messages are the C++ ones, which the CLI prints.
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "errors.hpp"
#include "io/io_error.hpp"

namespace granflow::python {

void bind_errors(pybind11::module_& m) {
  pybind11::register_exception<UsageError>(m, "UsageError", PyExc_ValueError);
  pybind11::register_exception<io::IoError>(m, "IoError", PyExc_OSError);
  pybind11::register_exception<NonFiniteError>(m, "NonFiniteError", PyExc_ArithmeticError);
  pybind11::register_exception<MinimisationError>(m, "MinimisationError", PyExc_RuntimeError);
}

}  // namespace granflow::python
