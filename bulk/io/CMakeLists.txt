add_library(stickslip_bulk_io output.cpp csv_header.cpp summary_file.cpp profiles_file.cpp contacts_file.cpp beta_table_file.cpp
            lammps_export.cpp lammps_analysis.cpp)
target_link_libraries(stickslip_bulk_io PUBLIC stickslip_bed stickslip_tables stickslip_common nlohmann_json::nlohmann_json)
target_compile_definitions(stickslip_bulk_io PRIVATE STICKSLIP_PLOT_SCRIPT_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
