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
