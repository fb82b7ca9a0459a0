// Keystore creation with OpenSSL's C API: EC keys on prime256v1, X.509 v3 certificates signed
// ecdsa-with-SHA256, S/MIME (PKCS#7, clear-signed, text) documents as `openssl smime -sign -text`
// writes them, and a CRL for revocation.
#include <openssl/rand.h>
#include <openssl/x509v3.h>

#include <filesystem>

#include "openssl_util.hpp"
#include "peral/security/keystore.hpp"
#include "peral/security/security_error.hpp"

namespace peral::security {

namespace fs = std::filesystem;
using namespace ossl;

KeystorePaths KeystorePaths::of(const std::string& dir) {
  KeystorePaths p;
  p.dir = dir;
  p.ca_cert = dir + "/ca.cert.pem";
  p.ca_key = dir + "/private/ca.key.pem";
  p.governance = dir + "/governance.p7s";
  p.governance_xml = dir + "/governance.xml";
  p.crl = dir + "/crl.pem";
  return p;
}

IdentityPaths KeystorePaths::identity(const std::string& name) const {
  IdentityPaths p;
  p.dir = dir + "/identities/" + name;
  p.cert = p.dir + "/cert.pem";
  p.key = p.dir + "/key.pem";
  p.permissions = p.dir + "/permissions.p7s";
  p.permissions_xml = p.dir + "/permissions.xml";
  return p;
}

namespace {

void check(bool ok, const std::string& what) {
  if (!ok) throw SecurityError("", what + " failed: " + last_error());
}

Ptr<EVP_PKEY> new_key() {
  Ptr<EVP_PKEY> k(EVP_EC_gen("P-256"));  // prime256v1
  check(k != nullptr, "EC P-256 key generation");
  return k;
}

void set_time(ASN1_TIME* t, std::time_t when) {
  check(ASN1_TIME_set(t, when) != nullptr, "certificate time");
}

void add_ext(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  X509_EXTENSION* e = X509V3_EXT_conf_nid(nullptr, &ctx, nid, value);
  check(e != nullptr, std::string("certificate extension ") + value);
  X509_add_ext(cert, e, -1);
  X509_EXTENSION_free(e);
}

// CA when issuer/issuer_key are null (self-signed).
Ptr<X509> make_cert(const std::string& cn, EVP_PKEY* key, const Validity& v, X509* issuer,
                    EVP_PKEY* issuer_key) {
  Ptr<X509> c(X509_new());
  check(c != nullptr, "X509_new");
  X509_set_version(c.get(), 2);  // v3
  std::uint64_t serial = 0;
  check(RAND_bytes(reinterpret_cast<unsigned char*>(&serial), sizeof serial) == 1, "random serial");
  ASN1_INTEGER_set_uint64(X509_get_serialNumber(c.get()), serial >> 1);  // positive
  set_time(X509_getm_notBefore(c.get()), v.not_before);
  set_time(X509_getm_notAfter(c.get()), v.not_after);
  X509_NAME* name = X509_get_subject_name(c.get());
  X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_ASC,
                             reinterpret_cast<const unsigned char*>(cn.c_str()), -1, -1, 0);
  X509_set_issuer_name(c.get(), issuer ? X509_get_subject_name(issuer) : name);
  X509_set_pubkey(c.get(), key);
  X509* signer = issuer ? issuer : c.get();
  if (!issuer) {
    add_ext(c.get(), signer, NID_basic_constraints, "critical,CA:TRUE");
    add_ext(c.get(), signer, NID_key_usage, "critical,keyCertSign,cRLSign,digitalSignature");
  } else {
    add_ext(c.get(), signer, NID_basic_constraints, "critical,CA:FALSE");
    add_ext(c.get(), signer, NID_key_usage, "critical,digitalSignature,keyAgreement");
  }
  add_ext(c.get(), signer, NID_subject_key_identifier, "hash");
  check(X509_sign(c.get(), issuer_key ? issuer_key : key, EVP_sha256()) > 0,
        "certificate signature");
  return c;
}

// Clear-signed S/MIME with a text/plain part, as DDS Security documents are distributed.
std::string smime_sign(const std::string& text, X509* ca, EVP_PKEY* ca_key) {
  const int flags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  Ptr<BIO> in(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
  Ptr<PKCS7> p7(PKCS7_sign(ca, ca_key, nullptr, in.get(), flags));
  check(p7 != nullptr, "S/MIME signature");
  Ptr<BIO> out(BIO_new(BIO_s_mem()));
  Ptr<BIO> again(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
  check(SMIME_write_PKCS7(out.get(), p7.get(), again.get(), flags) == 1, "S/MIME output");
  char* p = nullptr;
  long n = BIO_get_mem_data(out.get(), &p);
  return std::string(p, static_cast<std::size_t>(n));
}

struct Ca {
  Ptr<X509> cert;
  Ptr<EVP_PKEY> key;
};
Ca load_ca(const KeystorePaths& k) {
  Ca ca{read_cert(k.ca_cert), read_key(k.ca_key)};
  if (X509_check_private_key(ca.cert.get(), ca.key.get()) != 1)
    throw SecurityError(k.ca_key, "does not belong to " + k.ca_cert);
  return ca;
}

void write_identity(const KeystorePaths& k, const Ca& ca, const std::string& name, Role role,
                    const Validity& v, const DomainRange& domains) {
  if (name.empty() || name.find_first_of("/ ,=+<>#;\"\\") != std::string::npos)
    throw SecurityError(
        "", "identity name '" + name + "' must be non-empty without '/', spaces or ,=+<>#;\"\\");
  const auto p = k.identity(name);
  fs::create_directories(p.dir);
  auto key = new_key();
  auto cert = make_cert(name, key.get(), v, ca.cert.get(), ca.key.get());
  const std::string xml = permissions_xml("CN=" + name, role, v, domains);
  write_file(p.key, pem(key.get()), /*secret=*/true);
  write_file(p.cert, pem(cert.get()));
  write_file(p.permissions_xml, xml);
  write_file(p.permissions, smime_sign(xml, ca.cert.get(), ca.key.get()));
}

}  // namespace

KeystoreReport init_keystore(const KeystoreOptions& opt) {
  const auto k = KeystorePaths::of(opt.dir);
  if (fs::exists(k.ca_cert))
    throw SecurityError(k.ca_cert,
                        "a keystore exists here already (rotate with `peral security issue`)");
  if (opt.days < 1) throw SecurityError("", "--days must be >= 1, got " + std::to_string(opt.days));
  if (opt.robots.empty()) throw SecurityError("", "at least one robot identity is needed");
  if (opt.domains.min < 0 || opt.domains.max > 232 || opt.domains.min > opt.domains.max)
    throw SecurityError("", "domain range must lie in 0..232");
  fs::create_directories(opt.dir + "/private");
  fs::permissions(opt.dir + "/private", fs::perms::owner_all, fs::perm_options::replace);
  const Validity v = Validity::days_from_now(opt.days);
  Ca ca;
  ca.key = new_key();
  ca.cert = make_cert("PERAL CA", ca.key.get(), v, nullptr, nullptr);
  write_file(k.ca_key, pem(ca.key.get()), /*secret=*/true);
  write_file(k.ca_cert, pem(ca.cert.get()));
  const std::string gov = governance_xml(opt.domains);
  write_file(k.governance_xml, gov);
  write_file(k.governance, smime_sign(gov, ca.cert.get(), ca.key.get()));
  KeystoreReport r;
  r.files = {k.ca_cert, k.ca_key, k.governance};
  auto add = [&](const std::string& name, Role role) {
    write_identity(k, ca, name, role, v, opt.domains);
    r.identities.push_back(name + " (" + to_string(role) + ")");
    r.files.push_back(k.identity(name).dir + "/");
  };
  for (const auto& robot : opt.robots) {
    if (robot == "station" || robot == "teleop")
      throw SecurityError("", "robot name '" + robot + "' is reserved");
    add(robot, Role::Robot);
  }
  add("station", Role::Station);
  add("teleop", Role::Teleop);
  return r;
}

void issue_identity(const std::string& dir, const std::string& name, Role role, const Validity& v,
                    const DomainRange& domains) {
  const auto k = KeystorePaths::of(dir);
  if (!(v.not_after > v.not_before)) throw SecurityError("", "validity ends before it begins");
  write_identity(k, load_ca(k), name, role, v, domains);
}

std::uint64_t revoke_identity(const std::string& dir, const std::string& name) {
  const auto k = KeystorePaths::of(dir);
  const Ca ca = load_ca(k);
  const auto cert = read_cert(k.identity(name).cert);
  Ptr<X509_CRL> crl(X509_CRL_new());
  check(crl != nullptr, "X509_CRL_new");
  X509_CRL_set_version(crl.get(), 1);
  X509_CRL_set_issuer_name(crl.get(), X509_get_subject_name(ca.cert.get()));
  auto add = [&](const ASN1_INTEGER* serial, const ASN1_TIME* when) {
    X509_REVOKED* r = X509_REVOKED_new();
    X509_REVOKED_set_serialNumber(r, const_cast<ASN1_INTEGER*>(serial));
    X509_REVOKED_set_revocationDate(r, const_cast<ASN1_TIME*>(when));
    X509_CRL_add0_revoked(crl.get(), r);
  };
  if (fs::exists(k.crl)) {  // keep what was revoked before
    auto old = read_crl(k.crl);
    STACK_OF(X509_REVOKED)* list = X509_CRL_get_REVOKED(old.get());
    for (int i = 0; i < sk_X509_REVOKED_num(list); ++i) {
      const X509_REVOKED* r = sk_X509_REVOKED_value(list, i);
      if (ASN1_INTEGER_cmp(X509_REVOKED_get0_serialNumber(r), X509_get0_serialNumber(cert.get())) ==
          0)
        continue;
      add(X509_REVOKED_get0_serialNumber(r), X509_REVOKED_get0_revocationDate(r));
    }
  }
  Ptr<ASN1_TIME> now(ASN1_TIME_set(nullptr, std::time(nullptr)));
  add(X509_get0_serialNumber(cert.get()), now.get());
  X509_CRL_set1_lastUpdate(crl.get(), now.get());
  X509_CRL_set1_nextUpdate(crl.get(), X509_get0_notAfter(ca.cert.get()));  // the CA's end
  X509_CRL_sort(crl.get());
  check(X509_CRL_sign(crl.get(), ca.key.get(), EVP_sha256()) > 0, "CRL signature");
  write_file(k.crl, pem(crl.get()));
  std::uint64_t serial = 0;
  ASN1_INTEGER_get_uint64(&serial, X509_get0_serialNumber(cert.get()));
  return serial;
}

}  // namespace peral::security
