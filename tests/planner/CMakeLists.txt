peral_test(planner_core_test
  SOURCES test_trajectory.cpp test_astar.cpp test_goal_navigator.cpp
  LIBS peral::planner_core)
peral_test(planner_component_test
  SOURCES test_planner_component.cpp
  LIBS peral::planner_core peral::test_support)
peral_benchmark(bench_planner SOURCES bench_planner.cpp LIBS peral::planner_core)
