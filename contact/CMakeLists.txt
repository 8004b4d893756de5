# The LSD contact law: parameters, calibration (e_n → γ_n), the one evaluator (lsd_law.hpp).
add_library(stickslip_contact lsd_parameters.cpp)
target_include_directories(stickslip_contact PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(stickslip_contact PUBLIC cxx_std_20)
