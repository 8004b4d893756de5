add_library(stickslip_tables table.cpp angle_series.cpp phase_series.cpp lookup.cpp collision_map.cpp beta_table.cpp
            collision_map_cache.cpp)
target_link_libraries(stickslip_tables PUBLIC stickslip_impact PRIVATE GSL::gsl OpenMP::OpenMP_CXX)
