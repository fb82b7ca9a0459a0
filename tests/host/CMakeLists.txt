# Test-only plugins: built into lib/peral-test so `peral components` does not list them.
peral_component(TYPE test_required SOURCES required_component.cpp)
peral_component(TYPE thrower SOURCES thrower_component.cpp)
set_target_properties(peral_component_test_required peral_component_thrower PROPERTIES
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/peral-test)
peral_test(host_tests SOURCES test_config.cpp test_harness.cpp test_faults.cpp test_cloud_view.cpp
           test_timer_queue.cpp test_topic_registry.cpp test_param_binder.cpp test_config_locator.cpp test_profiler.cpp
           test_bounded_delivery.cpp test_config_set.cpp
           LIBS peral::test_support peral::host)
target_include_directories(host_tests PRIVATE ${CMAKE_SOURCE_DIR}/apps/peral/host/src)  # the host's parts
target_compile_definitions(host_tests PRIVATE PERAL_TEST_PLUGIN_DIR="${CMAKE_BINARY_DIR}/lib/peral-test")
peral_test(host_multiprocess_tests SERIAL SOURCES test_multiprocess.cpp LIBS peral::host)
add_dependencies(host_multiprocess_tests peral)
peral_benchmark(bench_delivery SOURCES bench_delivery.cpp LIBS peral::host peral::util)
peral_benchmark(bench_profiler SOURCES bench_profiler.cpp LIBS peral::host)
if(TARGET bench_profiler)
  target_include_directories(bench_profiler PRIVATE ${CMAKE_SOURCE_DIR}/apps/peral/host/src)
endif()
