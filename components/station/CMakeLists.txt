# Ground-station side: follows a robot over DDS, logs its state and keeps the latest map on disk.
peral_component(TYPE station SOURCES station_component.cpp)
