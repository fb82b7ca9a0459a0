# The runtime host engine (config, plugins, bus, executors, DDS bridge), used by the CLI,
# the test harness and the experiment runner.
add_library(peral_host SHARED src/host_config.cpp src/plugin_loader.cpp src/dds_bridge.cpp src/host.cpp)
add_library(peral::host ALIAS peral_host)
target_include_directories(peral_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(peral_host PUBLIC peral::sdk fastrtps fastcdr Threads::Threads ${CMAKE_DL_LIBS})
peral_warnings(peral_host)
