#include "openssl_util.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "peral/security/security_error.hpp"

namespace peral::security::ossl {

std::string last_error() {
  std::string s;
  for (unsigned long e; (e = ERR_get_error()) != 0;) {
    char buf[256];
    ERR_error_string_n(e, buf, sizeof buf);
    if (!s.empty()) s += "; ";
    s += buf;
  }
  return s;
}

std::string read_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw SecurityError(path, "not found");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SecurityError(path, "cannot be read");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_file(const std::string& path, const std::string& data, bool secret) {
  const std::string tmp = path + ".tmp";
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, secret ? 0600 : 0644);
  if (fd < 0) throw SecurityError(path, "cannot be written");
  std::size_t done = 0;
  while (done < data.size()) {
    ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n <= 0) {
      ::close(fd);
      throw SecurityError(path, "write failed");
    }
    done += static_cast<std::size_t>(n);
  }
  ::fsync(fd);
  ::close(fd);
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw SecurityError(path, "cannot be written (rename)");
}

namespace {
Ptr<BIO> mem(const std::string& s) {
  return Ptr<BIO>(BIO_new_mem_buf(s.data(), static_cast<int>(s.size())));
}
std::string drain(BIO* b) {
  char* p = nullptr;
  long n = BIO_get_mem_data(b, &p);
  return n > 0 ? std::string(p, static_cast<std::size_t>(n)) : std::string();
}
}  // namespace

// One PEM object of a file via OpenSSL's reader `R`, else SecurityError naming what was expected.
template <class T, class R>
Ptr<T> read_pem(const std::string& path, R reader, const char* what) {
  const std::string data = read_file(path);
  auto b = mem(data);
  Ptr<T> x(reader(b.get(), nullptr, nullptr, nullptr));
  if (!x) throw SecurityError(path, std::string("not a PEM ") + what + " (" + last_error() + ")");
  return x;
}

Ptr<X509> read_cert(const std::string& path) {
  return read_pem<X509>(path, PEM_read_bio_X509, "certificate");
}
Ptr<EVP_PKEY> read_key(const std::string& path) {
  return read_pem<EVP_PKEY>(path, PEM_read_bio_PrivateKey, "private key");
}
Ptr<X509_CRL> read_crl(const std::string& path) {
  return read_pem<X509_CRL>(path, PEM_read_bio_X509_CRL, "certificate revocation list");
}

std::string pem(X509* c) {
  Ptr<BIO> b(BIO_new(BIO_s_mem()));
  PEM_write_bio_X509(b.get(), c);
  return drain(b.get());
}
std::string pem(EVP_PKEY* k) {
  Ptr<BIO> b(BIO_new(BIO_s_mem()));
  PEM_write_bio_PrivateKey(b.get(), k, nullptr, nullptr, 0, nullptr, nullptr);
  return drain(b.get());
}
std::string pem(X509_CRL* c) {
  Ptr<BIO> b(BIO_new(BIO_s_mem()));
  PEM_write_bio_X509_CRL(b.get(), c);
  return drain(b.get());
}

std::time_t to_time_t(const ASN1_TIME* t) {
  std::tm tm{};
  if (!t || ASN1_TIME_to_tm(t, &tm) != 1) return 0;
  return ::timegm(&tm);
}

std::string name_string(const X509_NAME* n) {
  Ptr<BIO> b(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(b.get(), n, 0, XN_FLAG_RFC2253);
  return drain(b.get());
}

}  // namespace peral::security::ossl
