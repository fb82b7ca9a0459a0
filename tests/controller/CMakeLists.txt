peral_test(controller_core_test
  SOURCES drive_core_test.cpp excitation_test.cpp
  LIBS peral::controller_core)
