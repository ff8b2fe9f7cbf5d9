# The avalanche library: event catalogues (AQS and MD), CCDFs, the FSSA
# collapse fit with bootstrap intervals, and the fssa output file.
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
file(GLOB AVALANCHE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(granflow_avalanche STATIC ${AVALANCHE_SOURCES})
add_dependencies(granflow_avalanche granflow_layering)
target_link_libraries(granflow_avalanche PUBLIC granflow_io granflow_config PRIVATE PkgConfig::NLOPT)
