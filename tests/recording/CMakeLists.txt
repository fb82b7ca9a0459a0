# Recording: MCAP writer/reader round trips, truncated and corrupted files, ros2msg schemas;
# record -> play -> same map; an independent reader (@mcap/core under node) when present.
peral_test(recording_core_test SOURCES test_mcap.cpp test_ros2msg.cpp LIBS peral::recording_core)
peral_test(recording_test SERIAL SOURCES test_record_play.cpp LIBS peral::recording_core peral::util)
add_dependencies(recording_test peral)
peral_benchmark(bench_mcap SOURCES bench_mcap.cpp LIBS peral::recording_core)
