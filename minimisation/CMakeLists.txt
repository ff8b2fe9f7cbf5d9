# The minimisers: they see an abstract Objective and know no files, so the
# library links no HDF5, config or CLI code (not even granflow_core); of
# the engine it uses the thread team.
find_package(NLopt CONFIG REQUIRED)
find_package(SUNDIALS CONFIG REQUIRED)

add_library(granflow_minimisation STATIC
  fire.cpp lbfgs.cpp gradient_flow.cpp minimiser.cpp settings.cpp library_versions.cpp)
target_include_directories(granflow_minimisation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(granflow_minimisation
  PUBLIC granflow_engine_portable  # team.hpp; OpenMP
  PRIVATE NLopt::nlopt SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
          SUNDIALS::sunlinsolspgmr_shared)
# The same arithmetic rules as the core: no implicit fused multiply-adds, so
# one expression gives the same bits wherever it is compiled.
target_compile_options(granflow_minimisation PUBLIC ${GRANFLOW_WARNINGS} -fno-math-errno -ffp-contract=off)
if(GRANFLOW_NATIVE)
  target_compile_options(granflow_minimisation PUBLIC -march=native)
endif()
