# Packaging and deployment: one package list, install + out-of-tree component, deploy files.
add_test(NAME packaging.one_package_list COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_package_list.sh ${CMAKE_SOURCE_DIR})
# Install into a temporary prefix, build a component out of tree against it, run it with the
# stock ones (out_of_tree/).
add_test(NAME packaging.out_of_tree_component COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree_test.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(packaging.out_of_tree_component PROPERTIES TIMEOUT 300)
peral_test(deploy_files_test SOURCES test_deploy_files.cpp LIBS yaml-cpp)
peral_pin_tests_to_loopback()
