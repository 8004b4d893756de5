# The stickslip executable: main.cpp dispatches; each subcommand registers its options in its own file.
add_executable(stickslip main.cpp impact_command.cpp table_command.cpp precision_command.cpp bed_command.cpp analyze_command.cpp
               bed_options.cpp)
target_link_libraries(stickslip PRIVATE stickslip_collision stickslip_bulk CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(stickslip PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_definitions(stickslip PRIVATE STICKSLIP_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
