# The Python module `granflow` (pybind11): readers of run, analysis and fssa
# files and the analyses on numpy arrays, over the same libraries the CLI
# uses. Built into build/python, so PYTHONPATH=build/python imports it.
file(GLOB PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# NO_EXTRAS: no link-time optimisation of the module (minutes on two cores
# for a layer that only converts arrays).
pybind11_add_module(granflow_python MODULE NO_EXTRAS ${PYTHON_SOURCES})
set_target_properties(granflow_python PROPERTIES OUTPUT_NAME granflow
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(granflow_python PRIVATE granflow_analysis granflow_avalanche granflow_config)
add_dependencies(granflow_python granflow_layering)
