find_package(benchmark REQUIRED)

add_executable(bench_sweep bench_sweep.cpp)
cellpotts_configure_target(bench_sweep)
target_link_libraries(bench_sweep PRIVATE cellpotts::core benchmark::benchmark)
