// `import granflow`: the module's parts, registered once.
#include <pybind11/pybind11.h>

#include "bindings.hpp"

PYBIND11_MODULE(granflow, m) {
  m.doc() =
      "granflow on numpy arrays: read run, analysis and fssa files (read_run, read_analysis, read_fssa) and\n"
      "run the CLI's analyses on frames (spectrum, correlation, vorticity, clusters) and energy series\n"
      "(energy_drops, collapse). Errors carry the CLI's messages: UsageError (a ValueError) for bad options,\n"
      "IoError (an OSError) for unreadable files.";
  granflow::python::bind_errors(m);
  granflow::python::bind_readers(m);
  granflow::python::bind_analysis(m);
  granflow::python::bind_avalanche(m);
}
