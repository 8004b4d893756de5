add_library(stickslip_scene scene.cpp)
target_link_libraries(stickslip_scene PUBLIC stickslip_collision stickslip_contact stickslip_common
                      nlohmann_json::nlohmann_json)
