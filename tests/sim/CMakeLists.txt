# Simulator tests. The core tests link only peral::sim_core and need no plugins, so they are
# plain gtest executables (peral_test would also build every engineer's plugin first);
# the component test uses the lead's harness and the real sim plugin.
function(sim_core_test name)
  if(NOT BUILD_TESTING)
    return()
  endif()
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main peral::sim_core)
  target_compile_definitions(${name} PRIVATE PERAL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  peral_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

sim_core_test(test_sim_dynamics test_sphere_dynamics.cpp test_platform.cpp)
sim_core_test(test_sim_lidar test_mid360.cpp)
sim_core_test(test_sim_imu test_imu.cpp)
sim_core_test(test_sim_world test_world.cpp test_reference.cpp)
sim_core_test(test_sim_determinism test_determinism.cpp)

if(TARGET peral::test_support)
  peral_test(test_sim_component SOURCES test_sim_component.cpp LIBS peral::test_support)
  if(TARGET test_sim_component)
    add_dependencies(test_sim_component peral_component_sim)
  endif()
endif()

peral_benchmark(bench_sim SOURCES bench_sim.cpp LIBS peral::sim_core)
if(TARGET peral::test_support)
  peral_benchmark(bench_sim_component SOURCES bench_sim_component.cpp LIBS peral::test_support)
  if(TARGET bench_sim_component)
    add_dependencies(bench_sim_component peral_component_sim)
  endif()
endif()
