# granflow_analysis: the section-5 pipeline (spectrum, correlations,
# coarse-grained vorticity, clusters, fits). Reads run files only.
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
find_library(FFTW3_THREADS_LIBRARY NAMES fftw3_threads REQUIRED)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

file(GLOB ANALYSIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(granflow_analysis STATIC ${ANALYSIS_SOURCES})
add_dependencies(granflow_analysis granflow_layering)
target_link_libraries(granflow_analysis PUBLIC granflow_io
  PRIVATE ${FFTW3_THREADS_LIBRARY} PkgConfig::FFTW3 PkgConfig::NLOPT Eigen3::Eigen)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/fits.cpp ${CMAKE_CURRENT_SOURCE_DIR}/correlation.cpp ${CMAKE_CURRENT_SOURCE_DIR}/coarse_grain.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)  # GCC 12 false positives in AVX-512 intrinsics (Eigen, the pair kernel, the coarse-graining reductions)
