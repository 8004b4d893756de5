# bulk/ — the vibrofluidized bed of the reference paper (bulk/README.md), one library per folder, each
# using only the folders before it in this list (its includes run downwards only):
#   scene/     the scene as data: defaults, JSON, --set, validation
#   sampling/  the sampler (profiles, energies), per-contact records and the run's contact log
#   run/       the seam between a run and its dynamics: the engine interface, the stage clock and
#              grid, the particle state, the checkpoint byte format
#   soft/      the soft-sphere DEM engine and its neighbour list
#   event/     the event-driven engine: flight and contact prediction, the calendar
#   bed/       the run itself (Bed: stage plan, blow-up checks, checkpoints), the engine factory and
#              the memory estimate
#   io/        the run's output files, plots, LAMMPS export and analysis
foreach(part scene sampling run soft event bed io)
  add_subdirectory(${part})
endforeach()

# The whole of bulk/, for the app and the tests.
add_library(stickslip_bulk INTERFACE)
target_link_libraries(stickslip_bulk INTERFACE stickslip_bulk_io)
