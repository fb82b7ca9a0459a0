#include "peral/security/identity_check.hpp"

#include <openssl/x509_vfy.h>
#include <tinyxml2.h>

#include <algorithm>
#include <filesystem>

#include "openssl_util.hpp"
#include "peral/security/keystore.hpp"
#include "peral/security/security_error.hpp"

namespace peral::security {

using namespace ossl;

IdentityFiles identity_files(const std::string& dir, const std::string& identity) {
  const auto k = KeystorePaths::of(dir);
  const auto id = k.identity(identity);
  IdentityFiles f;
  f.identity = identity;
  f.ca_cert = k.ca_cert;
  f.governance = k.governance;
  f.cert = id.cert;
  f.key = id.key;
  f.permissions = id.permissions;
  std::error_code ec;
  if (std::filesystem::exists(k.crl, ec)) f.crl = k.crl;
  if (!std::filesystem::is_directory(id.dir, ec)) {
    std::string known;
    for (const auto& e : std::filesystem::directory_iterator(dir + "/identities", ec))
      known += (known.empty() ? "" : ", ") + e.path().filename().string();
    throw SecurityError(
        id.dir, "no identity '" + identity + "' in this keystore" +
                    (known.empty() ? std::string(" (not a keystore? see peral security init)")
                                   : "; identities: " + known));
  }
  return f;
}

namespace {

std::string date(std::time_t t) {
  return iso_utc(t) + " UTC";
}

void check_dates(const std::string& file, const std::string& what, std::time_t from, std::time_t to,
                 std::time_t now) {
  if (now < from) throw SecurityError(file, what + " is not valid before " + date(from));
  if (now > to) throw SecurityError(file, what + " expired on " + date(to));
}

Ptr<X509_STORE> store_with(X509* ca, X509_CRL* crl) {
  Ptr<X509_STORE> s(X509_STORE_new());
  X509_STORE_add_cert(s.get(), ca);
  if (crl) {
    X509_STORE_add_crl(s.get(), crl);
    X509_STORE_set_flags(s.get(), X509_V_FLAG_CRL_CHECK);
  }
  return s;
}

// The signed document's text when its S/MIME signature verifies against the CA.
std::string verified_text(const std::string& file, X509_STORE* store, const std::string& ca_file) {
  const std::string data = read_file(file);
  Ptr<BIO> in(BIO_new_mem_buf(data.data(), static_cast<int>(data.size())));
  BIO* content = nullptr;
  Ptr<PKCS7> p7(SMIME_read_PKCS7(in.get(), &content));
  Ptr<BIO> content_owner(content);
  if (!p7) throw SecurityError(file, "not an S/MIME signed document (" + last_error() + ")");
  Ptr<BIO> out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store, content, out.get(), PKCS7_TEXT) != 1)
    throw SecurityError(
        file,
        "signature does not verify against the CA " + ca_file +
            " (the file was changed after signing, or signed by another CA): " + last_error());
  char* p = nullptr;
  long n = BIO_get_mem_data(out.get(), &p);
  return n > 0 ? std::string(p, static_cast<std::size_t>(n)) : std::string();
}

std::string strip(std::string s) {
  s.erase(std::remove_if(s.begin(), s.end(), [](unsigned char c) { return std::isspace(c); }),
          s.end());
  return s;
}

const char* text_of(const tinyxml2::XMLElement* e, const char* child) {
  const auto* c = e ? e->FirstChildElement(child) : nullptr;
  return c && c->GetText() ? c->GetText() : nullptr;
}

}  // namespace

IdentitySummary check_identity(const IdentityFiles& f, std::time_t now) {
  // Every file present first, so the first message names the first missing one.
  for (const std::string* p : {&f.ca_cert, &f.governance, &f.cert, &f.key, &f.permissions})
    if (!std::filesystem::exists(*p))
      throw SecurityError(*p, "not found (identity '" + f.identity + "')");

  auto ca = read_cert(f.ca_cert);
  check_dates(f.ca_cert, "the CA certificate", to_time_t(X509_get0_notBefore(ca.get())),
              to_time_t(X509_get0_notAfter(ca.get())), now);
  Ptr<X509_CRL> crl;
  if (!f.crl.empty()) {
    crl = read_crl(f.crl);
    Ptr<EVP_PKEY> ca_pub(X509_get_pubkey(ca.get()));
    if (X509_CRL_verify(crl.get(), ca_pub.get()) != 1)
      throw SecurityError(
          f.crl, "not signed by the CA " + f.ca_cert + " (tampered, or from another keystore)");
  }

  auto cert = read_cert(f.cert);
  IdentitySummary sum;
  sum.subject = name_string(X509_get_subject_name(cert.get()));
  const std::time_t c_from = to_time_t(X509_get0_notBefore(cert.get()));
  const std::time_t c_to = to_time_t(X509_get0_notAfter(cert.get()));
  check_dates(f.cert, "the certificate of '" + f.identity + "'", c_from, c_to, now);
  {
    auto store = store_with(ca.get(), crl.get());
    Ptr<X509_STORE_CTX> ctx(X509_STORE_CTX_new());
    X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr);
    X509_VERIFY_PARAM_set_time(X509_STORE_CTX_get0_param(ctx.get()), now);
    if (X509_verify_cert(ctx.get()) != 1) {
      const int err = X509_STORE_CTX_get_error(ctx.get());
      if (err == X509_V_ERR_CERT_REVOKED)
        throw SecurityError(f.cert, "revoked (listed in " + f.crl + ")");
      throw SecurityError(f.cert, std::string("not a valid certificate of the CA ") + f.ca_cert +
                                      ": " + X509_verify_cert_error_string(err));
    }
  }
  auto key = read_key(f.key);
  if (X509_check_private_key(cert.get(), key.get()) != 1) {
    last_error();
    throw SecurityError(f.key, "is not the private key of " + f.cert);
  }

  auto store = store_with(ca.get(), nullptr);  // documents are signed by the CA certificate itself
  const std::string gov = verified_text(f.governance, store.get(), f.ca_cert);
  tinyxml2::XMLDocument gdoc;
  if (gdoc.Parse(gov.c_str(), gov.size()) != tinyxml2::XML_SUCCESS ||
      !gdoc.FirstChildElement("dds"))
    throw SecurityError(f.governance, "signed content is not a DDS Security governance document");

  const std::string perm = verified_text(f.permissions, store.get(), f.ca_cert);
  tinyxml2::XMLDocument pdoc;
  if (pdoc.Parse(perm.c_str(), perm.size()) != tinyxml2::XML_SUCCESS)
    throw SecurityError(f.permissions, "signed content is not XML");
  const auto* perms = pdoc.FirstChildElement("dds")
                          ? pdoc.FirstChildElement("dds")->FirstChildElement("permissions")
                          : nullptr;
  if (!perms) throw SecurityError(f.permissions, "signed content has no <dds><permissions>");
  const tinyxml2::XMLElement* grant = nullptr;
  for (auto* g = perms->FirstChildElement("grant"); g; g = g->NextSiblingElement("grant")) {
    const char* s = text_of(g, "subject_name");
    if (s && strip(s) == strip(sum.subject)) grant = g;
  }
  if (!grant)
    throw SecurityError(f.permissions,
                        "no grant for " + sum.subject + " (the permissions of another identity?)");
  const auto* validity = grant->FirstChildElement("validity");
  const char* nb = text_of(validity, "not_before");
  const char* na = text_of(validity, "not_after");
  const std::time_t g_from = nb ? parse_iso_utc(nb) : -1, g_to = na ? parse_iso_utc(na) : -1;
  if (g_from < 0 || g_to < 0)
    throw SecurityError(f.permissions, "grant of " + sum.subject + " has no valid <validity>");
  check_dates(f.permissions, "the grant of " + sum.subject, g_from, g_to, now);
  sum.not_after = std::min(c_to, g_to);
  return sum;
}

}  // namespace peral::security
