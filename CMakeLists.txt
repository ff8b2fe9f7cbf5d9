cmake_minimum_required(VERSION 3.25)
project(granflow VERSION 0.1.0 LANGUAGES C CXX)

option(GRANFLOW_TESTS "Build the test suite" ON)
option(GRANFLOW_BENCH "Build the benchmarks" OFF)
option(GRANFLOW_BROWSER_TESTS "Register the headless-Chromium tests of the report (make test-browser)" OFF)
option(GRANFLOW_NATIVE "Optimise for this machine's CPU (-march=native)" ON)
option(GRANFLOW_WERROR "Turn compiler warnings into errors (the test command sets it)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(OpenMP REQUIRED)
# Debian's shared HDF5 loads 30 further libraries (curl, OpenSSL, GnuTLS,
# Kerberos, LDAP) for its remote-file drivers, and the process then starts
# at 12.3 MB; with the archive, which brings only what granflow calls, 6.2 MB.
# --as-needed keeps the remote drivers' libraries off the binary.
option(GRANFLOW_STATIC_HDF5 "Link HDF5's static archive (a smaller process)" ON)
set(HDF5_USE_STATIC_LIBRARIES ${GRANFLOW_STATIC_HDF5})
find_package(HDF5 REQUIRED COMPONENTS C)
if(GRANFLOW_STATIC_HDF5)
  add_link_options(LINKER:--as-needed)
endif()
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)

# Code version for provenance: git describe when available.
execute_process(COMMAND git describe --always --dirty --tags
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE GRANFLOW_GIT
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT GRANFLOW_GIT)
  set(GRANFLOW_GIT "unknown")
endif()

# The layering is in the targets' links: the engine (src/*.hpp: box,
# particles, pair list, kernels, contact laws, observables, packing) needs
# OpenMP only; config, io, the shared driver plumbing (run), each driver,
# and the CLI build on it in that order. cmake/check_layering.cmake refuses,
# at every build, an include that crosses the layering the wrong way.
# granflow_engine_portable is the engine without a CPU target, for the
# kernel tests that pick their own -march (tests/CMakeLists.txt).
add_library(granflow_engine_portable INTERFACE)
target_include_directories(granflow_engine_portable INTERFACE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR})
target_link_libraries(granflow_engine_portable INTERFACE OpenMP::OpenMP_CXX)
# -fno-math-errno lets sqrt vectorise; it changes no result.
# -ffp-contract=off: no implicit fused multiply-adds, so one expression gives
# the same bits at every call site (wrap and cell assignment must agree).
set(GRANFLOW_WARNINGS -Wall -Wextra)
if(GRANFLOW_WERROR)
  list(APPEND GRANFLOW_WARNINGS -Werror)
endif()
target_compile_options(granflow_engine_portable INTERFACE ${GRANFLOW_WARNINGS} -fno-math-errno -ffp-contract=off)
add_library(granflow_engine INTERFACE)
target_link_libraries(granflow_engine INTERFACE granflow_engine_portable)
if(GRANFLOW_NATIVE)
  target_compile_options(granflow_engine INTERFACE -march=native)
endif()

add_custom_target(granflow_layering ALL
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -P ${CMAKE_SOURCE_DIR}/cmake/check_layering.cmake
  COMMENT "Checking the include layering")

function(granflow_library name folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${folder}/*.cpp)
  list(FILTER sources EXCLUDE REGEX ".*/src/cli/main\\.cpp$")
  add_library(${name} STATIC ${sources})
  add_dependencies(${name} granflow_layering)
endfunction()

granflow_library(granflow_config src/config)
target_link_libraries(granflow_config PUBLIC granflow_engine fmt::fmt PRIVATE PkgConfig::TOMLPP)

granflow_library(granflow_io src/io)
target_include_directories(granflow_io SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(granflow_io PUBLIC granflow_engine ${HDF5_C_LIBRARIES} fmt::fmt
  PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json PkgConfig::TOMLPP)
target_compile_definitions(granflow_io PRIVATE
  GRANFLOW_VERSION="${PROJECT_VERSION}" GRANFLOW_GIT="${GRANFLOW_GIT}"
  GRANFLOW_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")

granflow_library(granflow_run src/run)
target_link_libraries(granflow_run PUBLIC granflow_io granflow_config nlohmann_json::nlohmann_json)

add_subdirectory(minimisation)

add_subdirectory(src/analysis)

add_subdirectory(avalanche)

granflow_library(granflow_md dynamics)
target_link_libraries(granflow_md PUBLIC granflow_run granflow_minimisation)

granflow_library(granflow_aqs minimisation/aqs)
target_link_libraries(granflow_aqs PUBLIC granflow_run granflow_minimisation)

granflow_library(granflow_cli src/cli)
target_link_libraries(granflow_cli PUBLIC granflow_md granflow_aqs granflow_analysis granflow_avalanche CLI11::CLI11)
# `granflow report` runs this script (GRANFLOW_REPORT_SCRIPT overrides it at run time).
target_compile_definitions(granflow_cli PRIVATE
  GRANFLOW_REPORT_SCRIPT_DEFAULT="${CMAKE_SOURCE_DIR}/scripts/report/report.py")

# Everything, for the tests and the benchmarks.
add_library(granflow_core INTERFACE)
target_link_libraries(granflow_core INTERFACE granflow_cli)

add_executable(granflow src/cli/main.cpp)
target_link_libraries(granflow PRIVATE granflow_cli)

if(GRANFLOW_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GRANFLOW_BENCH)
  add_subdirectory(bench)
endif()
