add_library(stickslip_impact impact.cpp outcome.cpp verlet.cpp reference.cpp cvode.cpp impact_json.cpp)
target_link_libraries(stickslip_impact PUBLIC stickslip_contact stickslip_common nlohmann_json::nlohmann_json
                      PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
