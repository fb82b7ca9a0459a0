# Experiments: metrics core, plot library, experiment config/runner, end-to-end runs.
peral_test(metrics_core_test SOURCES test_metrics_core.cpp LIBS peral::metrics_core)

if(TARGET peral::experiment_core)
  # A stand-in robot plugin for runner tests, kept out of the main plugin directory.
  set(EXP_TEST_PLUGIN_DIR ${CMAKE_BINARY_DIR}/lib/peral-test)
  add_library(peral_component_exp_fake_robot MODULE fake_robot_component.cpp)
  set_target_properties(peral_component_exp_fake_robot PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${EXP_TEST_PLUGIN_DIR} PREFIX "lib" CXX_VISIBILITY_PRESET hidden)
  target_link_libraries(peral_component_exp_fake_robot PRIVATE peral::sdk)
  peral_warnings(peral_component_exp_fake_robot)

  peral_test(experiment_config_test SOURCES test_experiment_config.cpp test_plot.cpp test_summary_targets.cpp LIBS peral::experiment_core PNG::PNG)
  peral_test(experiment_e2e_test SOURCES test_experiment_e2e.cpp LIBS peral::experiment_core)
  peral_test(child_env_test SOURCES test_child_env.cpp LIBS peral::experiment_core)
  peral_test(deploy_test SOURCES test_deploy.cpp LIBS yaml-cpp)
  add_dependencies(deploy_test peral)
  target_compile_definitions(experiment_e2e_test PRIVATE EXP_TEST_PLUGIN_DIR="${EXP_TEST_PLUGIN_DIR}")
  add_dependencies(experiment_e2e_test peral peral_component_exp_fake_robot)
endif()

if(TARGET peral::experiment_core AND BUILD_TESTING)
  peral_test(stack_e2e_test SOURCES test_stack_e2e.cpp LIBS peral::experiment_core)
  add_dependencies(stack_e2e_test peral)
  peral_test(reference_independence_test SOURCES test_reference_independence.cpp LIBS peral::experiment_core)
  add_dependencies(reference_independence_test peral)
endif()
