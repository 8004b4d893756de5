add_library(stickslip_bed bed.cpp checkpoint.cpp engines.cpp)
target_link_libraries(stickslip_bed PUBLIC stickslip_soft stickslip_event)
