peral_component(TYPE test_required SOURCES required_component.cpp)
peral_test(host_tests SOURCES test_config.cpp test_harness.cpp test_faults.cpp test_cloud_view.cpp
           LIBS peral::test_support)
peral_test(host_multiprocess_tests SOURCES test_multiprocess.cpp LIBS peral::host)
add_dependencies(host_multiprocess_tests peral)
peral_benchmark(bench_delivery SOURCES bench_delivery.cpp LIBS peral::host)
