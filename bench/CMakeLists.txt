# Google Benchmark kernels. Built with the project (CI builds them), never run as tests.
set(STICKSLIP_BENCH_SIMD_FLAGS "-fno-math-errno" CACHE STRING
    "Extra compile options of bench/soa_simd_kernel.cpp only (e.g. add -march=native to try wider vectors)")
add_executable(bench_contact_kernel bench_contact_kernel.cpp soa_simd_kernel.cpp)
set_source_files_properties(soa_simd_kernel.cpp PROPERTIES COMPILE_OPTIONS "${STICKSLIP_BENCH_SIMD_FLAGS}")
target_link_libraries(bench_contact_kernel PRIVATE stickslip_contact benchmark::benchmark)

# Cost of one impact per integrator (reference, cvode Adams/BDF, verlet at t_c/10 and t_c/100).
add_executable(bench_impact bench_impact.cpp)
target_link_libraries(bench_impact PRIVATE stickslip_collision benchmark::benchmark)

# Cost of one bottom-wall prediction of the event-driven bed on the default scene's states.
add_executable(bench_event_prediction bench_event_prediction.cpp)
target_link_libraries(bench_event_prediction PRIVATE stickslip_event benchmark::benchmark)
target_compile_definitions(bench_event_prediction PRIVATE STICKSLIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The event engine's core on the default scene, unsampled: collisions per second, events per collision.
add_executable(bench_event_rate bench_event_rate.cpp)
target_link_libraries(bench_event_rate PRIVATE stickslip_bulk)

# The soft DEM and the event engine side by side on the default scene (simulated time per second).
add_executable(bench_engines bench_engines.cpp)
target_link_libraries(bench_engines PRIVATE stickslip_bulk)
