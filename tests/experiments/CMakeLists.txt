# Experiments: metrics core, plot library, experiment config/runner, end-to-end runs.
peral_test(metrics_core_test SOURCES metrics_core_test.cpp LIBS peral::metrics_core)
