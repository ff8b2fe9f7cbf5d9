find_package(GTest REQUIRED)
include(GoogleTest)
# One test binary per unit-test file; each TEST becomes a ctest entry. The
# folders mirror the sources: engine (src/*.hpp), io, config, dynamics and
# minimisation/aqs (the AQS driver and FIRE on the engine).
set(UNIT_TEST_FOLDERS engine io config dynamics minimisation/aqs)
set(UNIT_TESTS)
foreach(folder ${UNIT_TEST_FOLDERS})
  file(GLOB found CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/test_*.cpp)
  list(APPEND UNIT_TESTS ${found})
endforeach()
foreach(src ${UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE granflow_core GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE GRANFLOW_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  # Tests run side by side (ctest -j): idle OpenMP threads must sleep, not
  # spin, or oversubscribed cores slow every test down many times.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
endforeach()
# End-to-end CLI tests: shell scripts run against the built binary.
file(GLOB CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_*.sh)
foreach(script ${CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli_${name} COMMAND bash ${script} $<TARGET_FILE:granflow> ${CMAKE_CURRENT_SOURCE_DIR}/data)
  set_tests_properties(cli_${name} PROPERTIES TIMEOUT 600 ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
endforeach()
# The regression reference set (tests/data/reference, tests/data/README.md):
# fixed-seed runs redone and compared; the comparator's own test beside it.
add_test(NAME regression_reference COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check.py
  $<TARGET_FILE:granflow> ${CMAKE_CURRENT_SOURCE_DIR}/data/reference)
add_test(NAME regression_compare COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/test_compare.py
  ${CMAKE_CURRENT_SOURCE_DIR}/data/reference)
set_tests_properties(regression_reference regression_compare PROPERTIES TIMEOUT 300 ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
add_subdirectory(minimisation)
add_subdirectory(analysis)
add_subdirectory(avalanche)
# The pair-kernel test once more per x86-64 target, each with its own -march
# on the portable engine (no -march=native from granflow_engine): the AVX2
# path (x86-64-v3) and the scalar path (baseline x86-64) are tested here
# against the scalar reference loop, next to the native build above.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  file(READ /proc/cpuinfo host_cpuinfo LIMIT 8192)
  set(kernel_targets "scalar:x86-64")
  if(host_cpuinfo MATCHES "[ \t]avx2[ \t\n]")
    list(APPEND kernel_targets "avx2:x86-64-v3")
  else()
    message(STATUS "test_pair_kernel_avx2 not built: this host has no AVX2 to run it")
  endif()
  foreach(entry ${kernel_targets})
    string(REPLACE ":" ";" parts ${entry})
    list(GET parts 0 path)
    list(GET parts 1 march)
    set(name test_pair_kernel_${path})
    add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/engine/test_pair_kernel.cpp)
    target_link_libraries(${name} PRIVATE granflow_engine_portable GTest::gtest GTest::gtest_main)
    target_compile_options(${name} PRIVATE -march=${march})
    target_compile_definitions(${name} PRIVATE GRANFLOW_EXPECT_KERNEL="${path}")
    gtest_discover_tests(${name} TEST_SUFFIX .${path} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
  endforeach()
  # The native build must pick the widest path this host has.
  if(GRANFLOW_NATIVE)
    if(host_cpuinfo MATCHES "[ \t]avx512f[ \t\n]")
      target_compile_definitions(test_pair_kernel PRIVATE GRANFLOW_EXPECT_KERNEL="avx512")
    elseif(host_cpuinfo MATCHES "[ \t]avx2[ \t\n]")
      target_compile_definitions(test_pair_kernel PRIVATE GRANFLOW_EXPECT_KERNEL="avx2")
    endif()
  endif()
endif()

# The report's readers and unit conversions (scripts/report/gfinputs.py,
# units.py) on small HDF5 files each test writes itself.
file(GLOB REPORT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/report/test_*.py)
foreach(script ${REPORT_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME report_${name} COMMAND /usr/bin/python3 ${script})
  set_tests_properties(report_${name} PROPERTIES TIMEOUT 120)
endforeach()
# The report in headless Chromium (tests/browser): heavy, so only with
# GRANFLOW_BROWSER_TESTS=ON and labelled browser; `make test-browser` runs
# them, `make test` leaves the label out. Artefacts go to build/artefacts.
if(GRANFLOW_BROWSER_TESTS)
  set(BROWSER_ARTEFACTS ${CMAKE_BINARY_DIR}/artefacts)
  add_test(NAME browser_checker COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/browser/test_checker.py
    ${BROWSER_ARTEFACTS}/checker)
  add_test(NAME browser_report_page COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser/test_report_browser.sh
    $<TARGET_FILE:granflow> ${CMAKE_CURRENT_SOURCE_DIR}/data ${BROWSER_ARTEFACTS})
  set_tests_properties(browser_checker browser_report_page PROPERTIES LABELS browser RESOURCE_LOCK chromium
    ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
  set_tests_properties(browser_checker PROPERTIES TIMEOUT 300)
  set_tests_properties(browser_report_page PROPERTIES TIMEOUT 1200)
endif()
# The Python is checked by pyflakes (Debian's python3-pyflakes; ruff is not
# in Debian): unused or undefined names, imports, redefinitions.
add_test(NAME python_pyflakes COMMAND /usr/bin/python3 -m pyflakes scripts workflow bench tests examples
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(python_pyflakes PROPERTIES TIMEOUT 120)
# The C++ follows .clang-format (clang-format from Debian, by scripts/setup.sh).
add_test(NAME cpp_format COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/format_check.sh)
set_tests_properties(cpp_format PROPERTIES TIMEOUT 300)

# The Python module (python/): pytest on tests/python with the built module
# first on the path, and the example that plots E(k) from a run's arrays.
if(GRANFLOW_PYTHON)
  add_test(NAME python_module
    COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_module PROPERTIES TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;GRANFLOW_BINARY=$<TARGET_FILE:granflow>;OMP_WAIT_POLICY=PASSIVE")
  add_test(NAME python_example COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/run_example.sh
    $<TARGET_FILE:granflow> ${CMAKE_SOURCE_DIR}/examples/python/spectrum_from_arrays.py)
  set_tests_properties(python_example PROPERTIES TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;OMP_WAIT_POLICY=PASSIVE")
endif()

# The repository stands on its own: no file points into the developers'
# shared folder outside it (issue 24).
add_test(NAME repository_stands_alone
  COMMAND bash -c "! grep -rIn --exclude-dir='build*' --exclude-dir=.git -e '[.][.]/shared/' -e '/work/[s]hared' ${CMAKE_SOURCE_DIR}")

# Hostile inputs generated from fixed seeds at test time (tests/fuzz): byte
# flips, truncations, structured edits of run files, text edits, bad values.
add_test(NAME fuzz_corpus
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_corpus.py $<TARGET_FILE:granflow>
          ${CMAKE_CURRENT_SOURCE_DIR}/data --timeout 120)
set_tests_properties(fuzz_corpus PROPERTIES TIMEOUT 1200)
