# DDS Security (issue 16): the keystore and pre-flight checks without DDS, and real secured
# participants in separate processes on loopback.
peral_test(security_keystore_test SOURCES test_keystore.cpp LIBS peral::security)
peral_test(security_dds_test SERIAL SOURCES test_secure_dds.cpp LIBS peral::security)
add_dependencies(security_dds_test peral)
