peral_test(controller_core_test
  SOURCES drive_core_test.cpp excitation_test.cpp
  LIBS peral::controller_core)
peral_test(controller_component_test
  SOURCES controller_component_test.cpp serial_drive_test.cpp
  LIBS peral::controller_core peral::test_support)
