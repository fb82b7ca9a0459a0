# Mapping tests: completeness, insertion, files, detector, tracker (+ component, CLI when available).
peral_test(mapping_core_test
  SOURCES test_completeness.cpp test_mapper.cpp test_map_files.cpp test_detector.cpp test_tracker.cpp
  LIBS peral::mapping_core)
peral_benchmark(mapping_bench SOURCES bench_mapping.cpp LIBS peral::mapping_core)
