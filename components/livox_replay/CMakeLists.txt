# Livox packet replay: frames + IMU -> Mid-360 UDP packets (stands in for the sensor in the
# end-to-end driver test and the robot soak).
add_library(peral_livox_replay_core STATIC core/src/livox_packetizer.cpp)
add_library(peral::livox_replay_core ALIAS peral_livox_replay_core)
target_include_directories(peral_livox_replay_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
target_link_libraries(peral_livox_replay_core PUBLIC peral::lidar_ingest_core)
peral_warnings(peral_livox_replay_core)

peral_component(TYPE livox_replay SOURCES livox_replay_component.cpp LIBS peral::livox_replay_core peral::lidar_ingest_io)
