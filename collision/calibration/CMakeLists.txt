add_library(stickslip_calibration restitution_data.cpp least_squares.cpp calibration.cpp calibration_json.cpp
            dem_time_step.cpp)
target_link_libraries(stickslip_calibration PUBLIC stickslip_impact PRIVATE GSL::gsl OpenMP::OpenMP_CXX)
