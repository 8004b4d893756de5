# What the command line shares with the Python module (python/): the options of impact, table and
# calibrate turned into the solvers' inputs (and calibrate's outputs), and the run of a bed into its directory.
add_library(stickslip_app impact_request.cpp table_request.cpp calibrate_request.cpp bed_run.cpp)
target_link_libraries(stickslip_app PUBLIC stickslip_collision stickslip_calibration stickslip_bulk
                      nlohmann_json::nlohmann_json)
target_compile_definitions(stickslip_app PRIVATE STICKSLIP_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")

# The stickslip executable: main.cpp dispatches; each subcommand registers its options in its own file.
add_executable(stickslip main.cpp impact_command.cpp table_command.cpp precision_command.cpp bed_command.cpp
               analyze_command.cpp bed_options.cpp sweep_command.cpp sweep_ranks.cpp calibrate_command.cpp
               number_options.cpp)
target_link_libraries(stickslip PRIVATE stickslip_app stickslip_collision stickslip_calibration stickslip_bulk CLI11::CLI11
                      nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
set_target_properties(stickslip PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_definitions(stickslip PRIVATE STICKSLIP_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
# `stickslip sweep` over MPI ranks when started by mpirun (Debian libopenmpi-dev); without MPI the
# sweep runs in one process. MPI_Init is called by the sweep only, and only under mpirun.
enable_language(C)  # FindMPI's C component needs it
find_package(MPI COMPONENTS C)
if(MPI_C_FOUND)
  target_link_libraries(stickslip PRIVATE MPI::MPI_C)
  target_compile_definitions(stickslip PRIVATE STICKSLIP_HAVE_MPI)
  set_property(GLOBAL PROPERTY STICKSLIP_HAVE_MPI ON)  # tests/: the 2-rank sweep test
endif()
