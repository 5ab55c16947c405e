find_package(Catch2 REQUIRED)
find_package(Boost REQUIRED)
include(Catch)

add_executable(cellpotts_tests
  support/main.cpp
  core/test_random.cpp
  lattice/test_stencil.cpp
  lattice/test_lattice.cpp
  lattice/test_xtensor.cpp
  lattice/test_wide_labels.cpp
  lattice/test_neighbour_counts.cpp
  lattice/test_contacts.cpp
  hamiltonian/test_energy_conservation.cpp
  hamiltonian/test_surface.cpp
  hamiltonian/test_connectivity.cpp
  hamiltonian/test_switchable.cpp
  hamiltonian/test_chemotaxis.cpp
  hamiltonian/test_activity.cpp
  hamiltonian/test_persistence.cpp
  mc/test_samplers.cpp
  mc/test_uniform_lanes.cpp
  mc/test_parallel_sweep.cpp
  mc/test_distributed_sweep.cpp
  mc/test_acceptance.cpp
  model/test_crawling_cell.cpp
  pde/test_diffusion_solver.cpp
  pde/test_row_kernel.cpp
  model/test_simulation.cpp
  model/test_crawling_rules.cpp
  model/test_initializers.cpp
  model/test_life_cycle.cpp
  model/test_model_file.cpp
  model/test_tissue_labels.cpp
  analysis/test_msd.cpp
  analysis/test_furth.cpp
  analysis/test_synthetic.cpp
  analysis/test_polarization.cpp
  analysis/test_population.cpp
  io/test_checkpoint.cpp
  io/test_model_state.cpp
  run/test_driver.cpp
  io/test_trackmate.cpp
  io/test_pif.cpp
  io/test_vti.cpp
  io/test_lattice_image.cpp
  api/test_misuse.cpp)
cellpotts_configure_target(cellpotts_tests)
target_include_directories(cellpotts_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Real tracks and outside tools' results on them (provenance: tests/data/README.md).
set(CELLPOTTS_TEST_DATA "${CMAKE_CURRENT_SOURCE_DIR}/data")
target_compile_definitions(cellpotts_tests PRIVATE CELLPOTTS_TEST_DATA="${CELLPOTTS_TEST_DATA}")
target_link_libraries(cellpotts_tests PRIVATE cellpotts::cellpotts cellpotts::xtensor Catch2::Catch2 Boost::boost)
catch_discover_tests(cellpotts_tests)

# The engine's debug-mode checks (CELLPOTTS_ASSERT), on in this executable whatever the build.
add_executable(cellpotts_assertion_tests api/test_assertions.cpp)
cellpotts_configure_target(cellpotts_assertion_tests)
target_include_directories(cellpotts_assertion_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(cellpotts_assertion_tests PRIVATE CELLPOTTS_ASSERTIONS)
target_link_libraries(cellpotts_assertion_tests PRIVATE cellpotts::core Catch2::Catch2)
catch_discover_tests(cellpotts_assertion_tests)

# The package as users consume it (tests/consumer/run_consumer_test.cmake): the installed
# full package; cellpotts configured and installed core-only with every third-party package
# disabled; and add_subdirectory() core-only.
foreach(mode full core-only)
  add_test(NAME consumer_find_package_${mode}
    COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DPROJECT_DIR=${PROJECT_SOURCE_DIR}
      -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-${mode}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
  set_tests_properties(consumer_find_package_${mode} PROPERTIES TIMEOUT 600 LABELS packaging)
endforeach()
add_test(NAME consumer_add_subdirectory_core
  COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/add-subdirectory
    ${CMAKE_CURRENT_BINARY_DIR}/add-subdirectory --build-generator ${CMAKE_GENERATOR}
    --build-options -DCMAKE_BUILD_TYPE=Release -DCELLPOTTS_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    --test-command ${CMAKE_CURRENT_BINARY_DIR}/add-subdirectory/header_only_consumer)
set_tests_properties(consumer_add_subdirectory_core PROPERTIES TIMEOUT 600 LABELS packaging)

if(TARGET 010-single-cell)
  add_test(NAME example_010-single-cell COMMAND 010-single-cell --radius 8 --mcs 50)
  add_test(NAME example_010-single-cell_rejects_bad_option COMMAND 010-single-cell --radius 8 --sampler fast)
  set_tests_properties(example_010-single-cell_rejects_bad_option PROPERTIES WILL_FAIL TRUE)
endif()
if(TARGET 020-custom-term)
  add_test(NAME example_020-custom-term COMMAND 020-custom-term)
endif()

# The command-line driver end to end (outputs, reproducibility, bad input, kill and resume).
add_test(NAME cli_run COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_run.sh $<TARGET_FILE:cellpotts_cli>)
set_tests_properties(cli_run PROPERTIES TIMEOUT 600)
add_test(NAME cli_model_files COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_model_files.sh $<TARGET_FILE:cellpotts_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_model_files PROPERTIES TIMEOUT 600)
if(TARGET 040-act-cell-2d)
  set_property(TEST cli_model_files APPEND PROPERTY ENVIRONMENT "ACT_EXAMPLE=$<TARGET_FILE:040-act-cell-2d>")
endif()
add_test(NAME cli_analyze COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_analyze.sh $<TARGET_FILE:cellpotts_cli> ${CELLPOTTS_TEST_DATA})
set_tests_properties(cli_analyze PROPERTIES TIMEOUT 600)
# Regression tests for bad input and faults (docs/reliability.md).
add_test(NAME cli_faults COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_faults.sh $<TARGET_FILE:cellpotts_cli> ${CELLPOTTS_TEST_DATA})
set_tests_properties(cli_faults PROPERTIES TIMEOUT 900)

# The end-to-end scripts bound memory with ulimit -v, which a sanitized binary cannot live with.
if(CELLPOTTS_SANITIZE)
  set_tests_properties(cli_run cli_analyze cli_faults cli_model_files PROPERTIES ENVIRONMENT "CELLPOTTS_SANITIZED=1")
endif()

# The parallel sweep's blocks under ThreadSanitizer (header-only: no TSan build of the library).
if(NOT CELLPOTTS_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_executable(parallel_sweep_tsan sanitizers/tsan_parallel_sweep.cpp)
  target_link_libraries(parallel_sweep_tsan PRIVATE cellpotts::core)
  target_compile_options(parallel_sweep_tsan PRIVATE -fsanitize=thread -O1 -g)
  target_link_options(parallel_sweep_tsan PRIVATE -fsanitize=thread)
  add_test(NAME parallel_sweep_tsan COMMAND parallel_sweep_tsan)
  set_tests_properties(parallel_sweep_tsan PROPERTIES ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1:exitcode=66")
endif()

# The Python module (lib/python) against the C++ API, with Debian's pytest.
if(TARGET cellpotts_python)
  add_executable(cellpotts_python_reference python/reference.cpp)
  cellpotts_configure_target(cellpotts_python_reference)
  target_link_libraries(cellpotts_python_reference PRIVATE cellpotts::cellpotts)
  add_test(NAME python_module
    COMMAND ${CELLPOTTS_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_module PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CELLPOTTS_PYTHON_DIR};CELLPOTTS_REFERENCE=$<TARGET_FILE:cellpotts_python_reference>;CELLPOTTS_CLI=$<TARGET_FILE:cellpotts_cli>;CELLPOTTS_TEST_DATA=${CELLPOTTS_TEST_DATA};MPLBACKEND=Agg")
endif()

# Sweeps over MPI ranks and shards (docs/cluster.md).
if(CELLPOTTS_MPIEXEC)
  add_test(NAME cli_mpi_batch COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_mpi_batch.sh $<TARGET_FILE:cellpotts_cli> ${CELLPOTTS_MPIEXEC})
  set_tests_properties(cli_mpi_batch PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
  add_test(NAME cli_mpi_sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_mpi_sweep.sh $<TARGET_FILE:cellpotts_cli> ${CELLPOTTS_MPIEXEC} ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_mpi_sweep PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
endif()
if(TARGET 040-act-cell-2d)
  add_test(NAME example_040-act-cell-2d COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_act_cell.sh $<TARGET_FILE:040-act-cell-2d>)
endif()
if(TARGET 050-growing-cluster)
  add_test(NAME example_050-growing-cluster COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_growing_cluster.sh $<TARGET_FILE:050-growing-cluster>)
endif()
if(TARGET 060-custom-driver)
  add_test(NAME example_060-custom-driver COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_custom_driver.sh $<TARGET_FILE:060-custom-driver>)
endif()
if(TARGET 070-large-tissue)
  add_test(NAME example_070-large-tissue COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_large_tissue.sh $<TARGET_FILE:070-large-tissue>)
endif()
if(TARGET 010-single-cell AND TARGET 030-cell-sorting-2d AND TARGET 040-act-cell-2d AND TARGET 050-growing-cluster AND TARGET 060-custom-driver AND TARGET 070-large-tissue)
  add_test(NAME example_options COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_example_options.sh $<TARGET_FILE_DIR:010-single-cell>)
endif()
if(TARGET 030-cell-sorting-2d)
  add_test(NAME example_030-cell-sorting-2d COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cell_sorting.sh $<TARGET_FILE:030-cell-sorting-2d>)
endif()
