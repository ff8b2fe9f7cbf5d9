find_package(GTest REQUIRED)
include(GoogleTest)
# One test binary per unit-test file; each TEST becomes a ctest entry.
file(GLOB UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.cpp)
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
add_subdirectory(minimisation)
add_subdirectory(analysis)
add_subdirectory(avalanche)
