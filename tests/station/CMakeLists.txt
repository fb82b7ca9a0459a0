# Station: the ground station follows a simulated robot in another process over Fast DDS; its
# HTTP parser is total; its page works in headless Chromium (screenshots in test-artifacts/).
peral_test(station_tests SERIAL SOURCES test_station.cpp)
add_dependencies(station_tests peral)
peral_test(station_core_test SOURCES test_http.cpp test_station_state.cpp test_loopback_pinning.cpp
           LIBS peral::station_core nlohmann_json::nlohmann_json)
target_compile_definitions(station_core_test PRIVATE PERAL_CTEST="${CMAKE_CTEST_COMMAND}" PERAL_BUILD_DIR="${CMAKE_BINARY_DIR}")
peral_test(station_browser_test SERIAL SOURCES test_station_browser.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(station_browser_test peral)
target_compile_definitions(station_browser_test PRIVATE PERAL_ARTIFACT_DIR="${CMAKE_BINARY_DIR}/test-artifacts")
peral_test(station_transport_test SERIAL SOURCES test_transport.cpp test_teleop.cpp test_cli_set.cpp)
add_dependencies(station_transport_test peral)
