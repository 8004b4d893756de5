# The event-driven (hard-sphere) engine: exact free flight, first contact with the vibrating bottom
# wall, the top wall and between two spheres, the event calendar, and the engine that applies each
# collision through the collision map.
add_library(stickslip_event prediction.cpp calendar.cpp event_engine.cpp)
target_link_libraries(stickslip_event PUBLIC stickslip_run)
