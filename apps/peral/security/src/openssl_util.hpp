#pragma once
// Small RAII and I/O helpers around OpenSSL's C API (private to the security library).
#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>

#include <ctime>
#include <memory>
#include <string>

namespace peral::security::ossl {

struct Free {
  void operator()(BIO* p) const { BIO_free_all(p); }
  void operator()(X509* p) const { X509_free(p); }
  void operator()(X509_CRL* p) const { X509_CRL_free(p); }
  void operator()(X509_STORE* p) const { X509_STORE_free(p); }
  void operator()(X509_STORE_CTX* p) const { X509_STORE_CTX_free(p); }
  void operator()(EVP_PKEY* p) const { EVP_PKEY_free(p); }
  void operator()(PKCS7* p) const { PKCS7_free(p); }
  void operator()(ASN1_STRING* p) const { ASN1_STRING_free(p); }  // ASN1_TIME, ASN1_INTEGER
};
template <class T>
using Ptr = std::unique_ptr<T, Free>;

/// The last OpenSSL error as text ("" if none); clears the queue.
std::string last_error();

/// Whole file as bytes; SecurityError(file, "not found" / "cannot be read").
std::string read_file(const std::string& path);
/// Writes atomically-enough for key material: mode 0600 when `secret`, else 0644.
void write_file(const std::string& path, const std::string& data, bool secret = false);

Ptr<X509> read_cert(const std::string& path);     ///< PEM certificate, else SecurityError
Ptr<EVP_PKEY> read_key(const std::string& path);  ///< PEM private key, else SecurityError
Ptr<X509_CRL> read_crl(const std::string& path);  ///< PEM CRL, else SecurityError
std::string pem(X509* c);
std::string pem(EVP_PKEY* k);
std::string pem(X509_CRL* c);

/// UTC seconds since the epoch of an ASN1 time.
std::time_t to_time_t(const ASN1_TIME* t);

/// RFC 2253 form of a name, e.g. "CN=robot".
std::string name_string(const X509_NAME* n);

}  // namespace peral::security::ossl
