# Short functional soak of the composed robot process (45 s, serial: it runs in real time).
if(TARGET peral_component_sim AND TARGET peral_component_soak_monitor)
  add_test(NAME soak.short_robot_process COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/soak_short_test.sh
           ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/peral ${CMAKE_SOURCE_DIR})
  set_tests_properties(soak.short_robot_process PROPERTIES RUN_SERIAL TRUE TIMEOUT 240)
endif()
peral_test(soak_core_test SOURCES test_soak_core.cpp LIBS peral::soak_core)
peral_pin_tests_to_loopback()
