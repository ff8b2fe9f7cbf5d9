// The parts of the module, each adding its functions (module.cpp calls them).
#pragma once
#include <pybind11/pybind11.h>

namespace granflow::python {

void bind_errors(pybind11::module_& m);     // granflow's exceptions as Python classes
void bind_readers(pybind11::module_& m);    // read_run, read_analysis, read_fssa
void bind_analysis(pybind11::module_& m);   // spectrum, correlation, vorticity, clusters
void bind_avalanche(pybind11::module_& m);  // energy_drops, collapse

}  // namespace granflow::python
