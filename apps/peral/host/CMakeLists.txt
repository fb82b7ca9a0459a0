# The runtime host engine (config, plugins, bus, executors, DDS bridge), used by the CLI,
# the test harness and the experiment runner.
add_library(peral_host SHARED
  src/host_config.cpp src/plugin_loader.cpp src/dds_bridge.cpp src/host.cpp
  src/topic_registry.cpp src/timer_queue.cpp src/lockstep_executor.cpp src/threaded_executor.cpp
  src/supervisor.cpp src/param_binder.cpp src/config_locator.cpp src/logging.cpp src/seeding.cpp src/signals.cpp
  src/profiler.cpp src/latency_histogram.cpp src/profile_report.cpp)
add_library(peral::host ALIAS peral_host)
target_include_directories(peral_host PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# TBB is linked (and so loaded) up front: dlopening a plugin that pulls it in first (the sim,
# through Embree) can hang in TBB's start-up under the loader lock.
target_link_libraries(peral_host PUBLIC peral::sdk fastrtps fastcdr Threads::Threads ${CMAKE_DL_LIBS} PRIVATE TBB::tbb peral::util peral::security)
target_link_options(peral_host PRIVATE -Wl,--no-as-needed)
peral_warnings(peral_host)
