peral_test(controller_core_test
  SOURCES test_drive_core.cpp test_excitation.cpp test_safety_watchdog.cpp test_near_ground_cells.cpp
  LIBS peral::controller_core)
peral_test(controller_component_test
  SOURCES test_controller_component.cpp test_serial_drive.cpp
  LIBS peral::controller_core peral::controller_io peral::test_support)
# Closed loop with the simulator, when it is part of the build.
if(TARGET peral_component_sim)
  peral_test(controller_closed_loop_test
    SOURCES test_closed_loop.cpp
    LIBS peral::controller_core peral::planner_core peral::sim_core peral::test_support)
  # The sim plugin pulls in TBB (via Embree); TBB's initialiser deadlocks when it first loads
  # inside dlopen, so load it with the executable.
  if(TARGET TBB::tbb)
    target_link_libraries(controller_closed_loop_test PRIVATE TBB::tbb)
    target_link_options(controller_closed_loop_test PRIVATE -Wl,--no-as-needed)
  endif()
endif()
peral_benchmark(bench_controller SOURCES bench_controller.cpp LIBS peral::controller_core)
