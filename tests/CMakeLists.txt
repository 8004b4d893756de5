include(GoogleTest)
function(stickslip_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE stickslip_collision GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

stickslip_test(test_contact contact/test_lsd_parameters.cpp contact/test_lsd_law.cpp)
stickslip_test(test_collision collision/test_reference.cpp collision/test_table.cpp
               collision/test_extremes.cpp)
stickslip_test(test_cvode collision/test_cvode.cpp)

# The whole shipped grid against the reference: minutes, so labelled `long` (CI excludes it).
add_executable(test_cvode_long collision/test_cvode_long.cpp)
target_link_libraries(test_cvode_long PRIVATE stickslip_collision GTest::gtest_main OpenMP::OpenMP_CXX)
gtest_discover_tests(test_cvode_long DISCOVERY_TIMEOUT 60 PROPERTIES LABELS long TIMEOUT 3600)

# bulk/ (issue 4): the vibrated bed.
stickslip_test(test_bulk bulk/test_bed.cpp bulk/test_blow_up.cpp bulk/test_sampler.cpp bulk/test_neighbor.cpp)
target_link_libraries(test_bulk PRIVATE stickslip_bulk)
target_compile_definitions(test_bulk PRIVATE STICKSLIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# `stickslip bed` run through posix_spawn: exit codes, messages, files left behind.
stickslip_test(test_bulk_cli bulk/test_bed_cli.cpp)
target_link_libraries(test_bulk_cli PRIVATE stickslip_bulk)
add_dependencies(test_bulk_cli stickslip)
target_compile_definitions(test_bulk_cli PRIVATE STICKSLIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           STICKSLIP_BINARY="$<TARGET_FILE:stickslip>"
                           STICKSLIP_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/bulk_cli_tmp")
# impact and table: bad input is refused by name, exit code 2, nothing written.
add_test(NAME impact_cli_refuses_bad_restitution
         COMMAND sh -c "\"$0\" impact --kappa 0.5 --mu 1 --en 1.5 --angle 5 >\"$1.out\" 2>\"$1.err\"; rc=$?; test $rc -eq 2 && grep -q 'e_n = 1.5' \"$1.err\" && test ! -s \"$1.out\""
                 $<TARGET_FILE:stickslip> ${CMAKE_CURRENT_BINARY_DIR}/impact_bad_en)
add_test(NAME table_cli_refuses_bad_friction_and_writes_nothing
         COMMAND sh -c "rm -f \"$1.csv\"; \"$0\" table --kappa 0.5 --mu -1 --en 0.9 --angles 5 --out \"$1.csv\" 2>\"$1.err\"; rc=$?; test $rc -eq 2 && grep -q 'mu' \"$1.err\" && test ! -e \"$1.csv\""
                 $<TARGET_FILE:stickslip> ${CMAKE_CURRENT_BINARY_DIR}/table_bad_mu)
add_test(NAME impact_cli_refuses_verlet_above_stability_limit
         COMMAND sh -c "\"$0\" impact --integrator verlet --steps-per-tc 1.5 >\"$1.out\" 2>\"$1.err\"; rc=$?; test $rc -eq 2 && grep -q 'steps_per_tc' \"$1.err\" && test ! -s \"$1.out\""
                 $<TARGET_FILE:stickslip> ${CMAKE_CURRENT_BINARY_DIR}/impact_unstable)
