include(GoogleTest)
function(stickslip_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

stickslip_test(test_common common/test_csv.cpp)
target_link_libraries(test_common PRIVATE stickslip_common)
stickslip_test(test_contact contact/test_lsd_parameters.cpp contact/test_lsd_law.cpp)
target_link_libraries(test_contact PRIVATE stickslip_contact)
stickslip_test(test_collision collision/test_reference.cpp collision/test_table.cpp
               collision/test_extremes.cpp collision/test_outcome.cpp collision/test_collision_map.cpp
               collision/test_collision_map_cache.cpp)
target_link_libraries(test_collision PRIVATE stickslip_collision)
stickslip_test(test_cvode collision/test_cvode.cpp)
target_link_libraries(test_cvode PRIVATE stickslip_collision)
# The calibration library (collision/calibration/calibration.hpp): synthetic recovery, coverage, refusals, time step.
stickslip_test(test_calibration collision/test_calibration.cpp)
target_link_libraries(test_calibration PRIVATE stickslip_calibration GSL::gsl)  # gsl_cdf: Student t rates

# The whole shipped grid against the reference: minutes, so labelled `long` (CI excludes it).
add_executable(test_cvode_long collision/test_cvode_long.cpp)
target_link_libraries(test_cvode_long PRIVATE stickslip_collision GTest::gtest_main OpenMP::OpenMP_CXX)
gtest_discover_tests(test_cvode_long DISCOVERY_TIMEOUT 60 PROPERTIES LABELS long TIMEOUT 3600)

# bulk/ (issue 4): the vibrated bed.
stickslip_test(test_bulk bulk/test_bed.cpp bulk/test_scene.cpp bulk/test_event_engine.cpp bulk/test_blow_up.cpp
               bulk/test_sampler.cpp bulk/test_neighbor.cpp bulk/test_lammps.cpp)
target_link_libraries(test_bulk PRIVATE stickslip_bulk)
target_compile_definitions(test_bulk PRIVATE STICKSLIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# `stickslip bed` run through posix_spawn: exit codes, messages, files left behind.
stickslip_test(test_bulk_cli bulk/test_bed_cli.cpp bulk/test_bed_cli_limits.cpp)
target_link_libraries(test_bulk_cli PRIVATE stickslip_bulk)
target_include_directories(test_bulk_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/app)
add_dependencies(test_bulk_cli stickslip)
target_compile_definitions(test_bulk_cli PRIVATE STICKSLIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           STICKSLIP_BINARY="$<TARGET_FILE:stickslip>"
                           STICKSLIP_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/bulk_cli_tmp")

# Every reference in the tree resolves inside it (docs/model.md, not files outside the repository).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME docs_references_resolve
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_references.py ${PROJECT_SOURCE_DIR})
  add_test(NAME docs_references_checker_finds_planted_errors
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_references.py --self-test)
  # Includes run downwards only between the folders (scripts/check_layers.py has the order).
  add_test(NAME includes_run_downwards
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_layers.py ${PROJECT_SOURCE_DIR})
  add_test(NAME includes_checker_finds_planted_errors
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_layers.py --self-test)
endif()

# bulk/event: prediction kernels and calendar of the event-driven bed.
add_executable(test_event_prediction bulk/test_event_prediction.cpp)
target_link_libraries(test_event_prediction PRIVATE stickslip_event GTest::gtest_main)
gtest_discover_tests(test_event_prediction DISCOVERY_TIMEOUT 60)

# tests/app: the stickslip executable driven as a user would (cli_runner.hpp: argument vector, exit
# code, stdout, stderr, files left behind).
add_executable(test_app app/test_plot.cpp app/test_impact_cli.cpp app/test_table_cli.cpp app/test_main_cli.cpp)
target_link_libraries(test_app PRIVATE stickslip_collision nlohmann_json::nlohmann_json GTest::gtest_main)
target_include_directories(test_app PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_app PRIVATE STICKSLIP_BINARY="$<TARGET_FILE:stickslip>"
                           STICKSLIP_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/app_tmp")
add_dependencies(test_app stickslip)
gtest_discover_tests(test_app DISCOVERY_TIMEOUT 60)
# `stickslip sweep` (tests/app/test_sweep_cli.cpp); the 2-rank test only where mpirun is installed.
add_executable(test_sweep_cli app/test_sweep_cli.cpp)
target_link_libraries(test_sweep_cli PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
target_include_directories(test_sweep_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/app)
target_compile_definitions(test_sweep_cli PRIVATE STICKSLIP_BINARY="$<TARGET_FILE:stickslip>"
                           STICKSLIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           STICKSLIP_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/sweep_tmp")
find_program(STICKSLIP_MPIRUN_PROGRAM mpirun)
get_property(stickslip_have_mpi GLOBAL PROPERTY STICKSLIP_HAVE_MPI)
if(STICKSLIP_MPIRUN_PROGRAM AND stickslip_have_mpi)
  target_compile_definitions(test_sweep_cli PRIVATE STICKSLIP_MPIRUN="${STICKSLIP_MPIRUN_PROGRAM}")
endif()
add_dependencies(test_sweep_cli stickslip)
gtest_discover_tests(test_sweep_cli DISCOVERY_TIMEOUT 60)
# `stickslip calibrate` (tests/app/test_calibrate_cli.cpp), incl. its law.json run by `stickslip bed`.
add_executable(test_calibrate_cli app/test_calibrate_cli.cpp)
target_link_libraries(test_calibrate_cli PRIVATE nlohmann_json::nlohmann_json fmt::fmt GTest::gtest_main)
target_include_directories(test_calibrate_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/app)
target_compile_definitions(test_calibrate_cli PRIVATE STICKSLIP_BINARY="$<TARGET_FILE:stickslip>"
                           STICKSLIP_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/calibrate_tmp")
add_dependencies(test_calibrate_cli stickslip)
gtest_discover_tests(test_calibrate_cli DISCOVERY_TIMEOUT 60)
# The version of a build from a tree without .git (the scratch directory is outside any checkout).
add_test(NAME version_without_git
         COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DWORK=/tmp/stickslip_version_test_${PROJECT_VERSION}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/app/version_without_git.cmake)
# The CLI at extreme values (every scene key, both engines, and the numeric options of bed, impact and
# table through 0, -1, +-1e+-300, NaN, inf, huge integers, empty): refused by name or finite outputs,
# within a time bound. ~1300 runs, minutes: labelled `long`.
if(Python3_Interpreter_FOUND)
  add_test(NAME cli_fuzz
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/app/fuzz_cli.py $<TARGET_FILE:stickslip>
                   ${CMAKE_CURRENT_SOURCE_DIR}/bulk/small_scene.json ${CMAKE_CURRENT_BINARY_DIR}/cli_fuzz_tmp)
  set_tests_properties(cli_fuzz PROPERTIES LABELS long TIMEOUT 3600)
endif()
