# collision/ — one binary collision and what is built from many of them, one library per folder:
#   solver/       the impact solver (reference, cvode, verlet), the lab-frame outcome algebra, JSON
#   tables/       β(γ) and e_n(γ) tables, their lookup, and the event engine's collision map
#   calibration/  LSD parameters from measured restitution (least squares on the reference solver,
#                 GSL multifit_nlinear) and the DEM time step they need (collision/calibration/calibration.hpp)
add_subdirectory(solver)
add_subdirectory(tables)
add_subdirectory(calibration)

# The solver and the tables, for the bed and the app.
add_library(stickslip_collision INTERFACE)
target_link_libraries(stickslip_collision INTERFACE stickslip_impact stickslip_tables)
