# Unit tests of the minimisers, one binary per file as in tests/CMakeLists.txt;
# they link the minimisation library only (the landscapes are in
# tests/minimisation/fixtures), plus Eigen for the Hessian spectra the bounds use.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
file(GLOB MINIMISATION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${MINIMISATION_TESTS})
  get_filename_component(name ${src} NAME_WE)
  set(name minimisation_${name})
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE granflow_minimisation Eigen3::Eigen GTest::gtest GTest::gtest_main)
  # GCC 12 warns falsely inside Eigen's AVX-512 kernels under -march=native.
  target_compile_options(${name} PRIVATE -Wno-maybe-uninitialized)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
endforeach()
