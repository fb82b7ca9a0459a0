# DDS Security tooling without DDS: keystore creation (CA, identities, signed governance and
# permissions, CRL) and the pre-flight check of a participant's files. OpenSSL's libcrypto, and
# tinyxml2 (already a Fast DDS dependency) to read the signed permissions back.
find_library(PERAL_TINYXML2 tinyxml2 REQUIRED)
add_library(peral_security STATIC src/openssl_util.cpp src/documents.cpp src/keystore.cpp src/identity_check.cpp)
add_library(peral::security ALIAS peral_security)
set_target_properties(peral_security PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(peral_security PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(peral_security PUBLIC OpenSSL::Crypto PRIVATE ${PERAL_TINYXML2})
peral_warnings(peral_security)
