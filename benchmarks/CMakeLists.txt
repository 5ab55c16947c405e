find_package(benchmark REQUIRED)

add_executable(bench_sweep bench_sweep.cpp)
cellpotts_configure_target(bench_sweep)
target_link_libraries(bench_sweep PRIVATE cellpotts::core benchmark::benchmark)

add_executable(bench_model bench_model.cpp)
cellpotts_configure_target(bench_model)
target_link_libraries(bench_model PRIVATE cellpotts::cellpotts benchmark::benchmark)

add_executable(bench_analysis bench_analysis.cpp)
cellpotts_configure_target(bench_analysis)
target_link_libraries(bench_analysis PRIVATE cellpotts::cellpotts benchmark::benchmark)

add_executable(bench_tissue bench_tissue.cpp)
cellpotts_configure_target(bench_tissue)
target_link_libraries(bench_tissue PRIVATE cellpotts::core benchmark::benchmark)

add_executable(bench_terms bench_terms.cpp)
cellpotts_configure_target(bench_terms)
target_link_libraries(bench_terms PRIVATE cellpotts::core benchmark::benchmark)

add_executable(bench_model_file bench_model_file.cpp)
cellpotts_configure_target(bench_model_file)
target_compile_definitions(bench_model_file PRIVATE CELLPOTTS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_model_file PRIVATE cellpotts::cellpotts benchmark::benchmark)
