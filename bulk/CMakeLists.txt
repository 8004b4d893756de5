# bulk/ — the vibrofluidized-bed DEM of the reference paper (issue 4): scene, neighbour search,
# the time step over contact::LsdLaw, sampling, per-contact records, checkpoints, outputs.
add_library(stickslip_bulk scene.cpp particles.cpp neighbor.cpp contacts.cpp contact_log.cpp sampler.cpp bed.cpp
            soft_engine.cpp event_engine.cpp engines.cpp checkpoint.cpp output.cpp
            lammps_export.cpp lammps_analysis.cpp)
target_link_libraries(stickslip_bulk PUBLIC stickslip_event stickslip_collision stickslip_contact stickslip_common
                      nlohmann_json::nlohmann_json GSL::gsl)
target_compile_definitions(stickslip_bulk PRIVATE STICKSLIP_BULK_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# bulk/event — kernels of the event-driven (hard-sphere) bed: exact free flight, first contact with
# the vibrating bottom wall, the top wall and between two spheres, and the event calendar.
add_library(stickslip_event event/prediction.cpp event/calendar.cpp)
target_link_libraries(stickslip_event PUBLIC stickslip_contact nlohmann_json::nlohmann_json)
