add_library(stickslip_sampling sampler.cpp contact_record.cpp contact_log.cpp)
target_link_libraries(stickslip_sampling PUBLIC stickslip_scene stickslip_collision GSL::gsl)
