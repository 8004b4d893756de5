add_library(stickslip_soft soft_engine.cpp neighbor.cpp)
target_link_libraries(stickslip_soft PUBLIC stickslip_run)
