find_package(benchmark REQUIRED)
add_executable(bench_forces bench_forces.cpp)
target_link_libraries(bench_forces PRIVATE granflow_core benchmark::benchmark)
