# Mapping tests: completeness, insertion, files, detector, tracker (+ component, CLI when available).
peral_test(mapping_core_test
  SOURCES test_completeness.cpp test_mapper.cpp test_map_files.cpp test_detector.cpp test_tracker.cpp test_map_cli.cpp
  LIBS peral::mapping_core)
peral_benchmark(mapping_bench SOURCES bench_mapping.cpp LIBS peral::mapping_core)
if(TARGET peral::test_support)
  peral_test(mapping_component_test SOURCES test_mapping_component.cpp LIBS peral::test_support peral::mapping_core)
endif()
