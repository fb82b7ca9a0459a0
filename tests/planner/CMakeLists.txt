peral_test(planner_core_test
  SOURCES trajectory_test.cpp astar_test.cpp
  LIBS peral::planner_core)
