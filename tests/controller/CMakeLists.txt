peral_test(controller_core_test
  SOURCES drive_core_test.cpp excitation_test.cpp safety_watchdog_test.cpp
  LIBS peral::controller_core)
peral_test(controller_component_test
  SOURCES controller_component_test.cpp serial_drive_test.cpp
  LIBS peral::controller_core peral::controller_io peral::test_support)
# Closed loop with the simulator, when it is part of the build.
if(TARGET peral_component_sim)
  peral_test(controller_closed_loop_test
    SOURCES closed_loop_test.cpp
    LIBS peral::controller_core peral::planner_core peral::sim_core peral::test_support)
  # The sim plugin pulls in TBB (via Embree); TBB's initialiser deadlocks when it first loads
  # inside dlopen, so load it with the executable.
  if(TARGET TBB::tbb)
    target_link_libraries(controller_closed_loop_test PRIVATE TBB::tbb)
    target_link_options(controller_closed_loop_test PRIVATE -Wl,--no-as-needed)
  endif()
endif()
peral_benchmark(bench_controller SOURCES bench_controller.cpp LIBS peral::controller_core)
