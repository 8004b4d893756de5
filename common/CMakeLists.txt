# Pieces every module shares: the code version and output metadata.
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/stickslip/version.hpp @ONLY)
add_library(stickslip_common INTERFACE)
target_include_directories(stickslip_common INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/generated ${PROJECT_SOURCE_DIR})
