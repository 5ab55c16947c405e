# libFuzzer harnesses for the readers of outside input (scripts/fuzz.sh builds and runs them).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "CELLPOTTS_BUILD_FUZZERS needs clang (CXX=clang++)")
endif()
foreach(h fuzz_config fuzz_tracks_csv fuzz_checkpoint fuzz_checkpoint_share fuzz_trackmate_xml fuzz_run_trajectory fuzz_per_cell_fits fuzz_pif fuzz_vti
          fuzz_model_toml fuzz_cc3d_xml)
  add_executable(${h} ${h}.cpp)
  cellpotts_configure_target(${h})
  target_compile_options(${h} PRIVATE -fsanitize=fuzzer)
  target_link_options(${h} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${h} PRIVATE cellpotts::cellpotts)
endforeach()
add_executable(fuzz_make_corpus make_corpus.cpp)
target_link_libraries(fuzz_make_corpus PRIVATE cellpotts::cellpotts)
