# The LSD contact law: parameters, calibration (e_n → γ_n), the one evaluator (lsd_law.hpp).
add_library(stickslip_contact lsd_parameters.cpp)
target_include_directories(stickslip_contact PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(stickslip_contact PUBLIC stickslip_common)  # common/parameter_error.hpp
target_compile_features(stickslip_contact PUBLIC cxx_std_20)
