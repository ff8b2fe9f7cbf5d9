cmake_minimum_required(VERSION 3.25)
project(granflow VERSION 0.1.0 LANGUAGES C CXX)

option(GRANFLOW_TESTS "Build the test suite" ON)
option(GRANFLOW_BENCH "Build the benchmarks" OFF)
option(GRANFLOW_NATIVE "Optimise for this machine's CPU (-march=native)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(OpenMP REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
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

file(GLOB_RECURSE CORE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/src/*.cpp ${CMAKE_SOURCE_DIR}/dynamics/*.cpp)
list(FILTER CORE_SOURCES EXCLUDE REGEX ".*/src/cli/main\\.cpp$")
# fssa needs the avalanche library, which itself builds on the core.
list(FILTER CORE_SOURCES EXCLUDE REGEX ".*/src/cli/fssa_command\\.cpp$")
add_library(granflow_core STATIC ${CORE_SOURCES})
target_include_directories(granflow_core PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR})
target_include_directories(granflow_core SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(granflow_core PUBLIC OpenMP::OpenMP_CXX ${HDF5_C_LIBRARIES}
  CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json PkgConfig::TOMLPP)
target_compile_definitions(granflow_core PUBLIC
  GRANFLOW_VERSION="${PROJECT_VERSION}" GRANFLOW_GIT="${GRANFLOW_GIT}"
  GRANFLOW_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
# -fno-math-errno lets sqrt vectorise; it changes no result.
# -ffp-contract=off: no implicit fused multiply-adds, so one expression gives
# the same bits at every call site (wrap and cell assignment must agree).
target_compile_options(granflow_core PUBLIC -Wall -Wextra -fno-math-errno -ffp-contract=off)
if(GRANFLOW_NATIVE)
  target_compile_options(granflow_core PUBLIC -march=native)
endif()

add_subdirectory(avalanche)

add_executable(granflow src/cli/main.cpp src/cli/fssa_command.cpp)
target_link_libraries(granflow PRIVATE granflow_core granflow_avalanche)

if(GRANFLOW_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GRANFLOW_BENCH)
  add_subdirectory(bench)
endif()
