add_library(stickslip_run engine.cpp particles.cpp)
target_link_libraries(stickslip_run PUBLIC stickslip_sampling stickslip_scene GSL::gsl)
