# The ground station follows a simulated robot in another process over Fast DDS.
peral_test(station_tests SERIAL SOURCES test_station.cpp)
add_dependencies(station_tests peral)
