include(GoogleTest)
function(stickslip_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE stickslip_collision GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

stickslip_test(test_contact contact/test_lsd_parameters.cpp contact/test_lsd_law.cpp)
stickslip_test(test_collision collision/test_reference.cpp collision/test_table.cpp
               collision/test_extremes.cpp)
