peral_test(planner_core_test
  SOURCES trajectory_test.cpp astar_test.cpp goal_navigator_test.cpp
  LIBS peral::planner_core)
peral_test(planner_component_test
  SOURCES planner_component_test.cpp
  LIBS peral::planner_core peral::test_support)
peral_benchmark(bench_planner SOURCES bench_planner.cpp LIBS peral::planner_core)
