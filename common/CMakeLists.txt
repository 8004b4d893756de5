# Pieces every module shares: the code version recorded in outputs (refreshed at every build).
set(version_header ${CMAKE_CURRENT_BINARY_DIR}/generated/stickslip/version.hpp)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/generated/stickslip)
add_custom_target(stickslip_version_header
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${version_header} -DBASE=${PROJECT_VERSION}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/gen_version.cmake
  BYPRODUCTS ${version_header}
  COMMENT "stickslip version header")
add_library(stickslip_common INTERFACE)
add_dependencies(stickslip_common stickslip_version_header)
target_include_directories(stickslip_common INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/generated ${PROJECT_SOURCE_DIR})
target_link_libraries(stickslip_common INTERFACE fmt::fmt)  # every string the code formats: {fmt}
