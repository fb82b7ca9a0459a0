#pragma once
// A PERAL DDS Security keystore: one CA (prime256v1 ECDSA, the curve and signature DDS Security's
// PKI-DH and Access-Permissions plugins expect) that signs every identity certificate, the
// governance document and each identity's permissions. Layout under DIR:
//   ca.cert.pem                       CA certificate (public; every participant needs it)
//   private/ca.key.pem                CA private key: keep it off the robot; needed to issue/revoke
//   governance.xml, governance.p7s    domain rules (source, and the S/MIME-signed file DDS loads)
//   crl.pem                           revoked identities (only after `peral security revoke`)
//   identities/NAME/cert.pem key.pem permissions.xml permissions.p7s
#include <cstdint>
#include <ctime>
#include <string>
#include <vector>

namespace peral::security {

/// What an identity may do on the bus (docs/ and README list the topics).
enum class Role {
  Robot,    ///< publishes telemetry; subscribes to cmd/manual, goal, map/save
  Station,  ///< subscribes to telemetry only
  Teleop,   ///< subscribes to telemetry; publishes cmd/manual and goal
};
Role parse_role(const std::string& s);  ///< robot|station|teleop, else SecurityError
const char* to_string(Role r);

struct IdentityPaths {
  std::string dir;
  std::string cert;             ///< identities/NAME/cert.pem
  std::string key;              ///< identities/NAME/key.pem
  std::string permissions;      ///< identities/NAME/permissions.p7s (signed)
  std::string permissions_xml;  ///< identities/NAME/permissions.xml (its readable source)
};

struct KeystorePaths {
  std::string dir;
  std::string ca_cert, ca_key, governance, governance_xml, crl;
  static KeystorePaths of(const std::string& dir);
  IdentityPaths identity(const std::string& name) const;
};

/// Validity of a certificate and its permissions grant, as UTC seconds since the epoch.
struct Validity {
  std::time_t not_before{0};
  std::time_t not_after{0};
  static Validity days_from_now(int days);
};

struct DomainRange {
  int min{0};    ///< first DDS domain id the keystore's documents cover
  int max{232};  ///< last
};

struct KeystoreOptions {
  std::string dir;
  std::vector<std::string> robots{"robot"};  ///< one robot identity each
  int days{365};                             ///< [days] validity of the CA, certificates and grants
  DomainRange domains;
};

/// Names of what init wrote, for the CLI's summary.
struct KeystoreReport {
  std::vector<std::string> identities;
  std::vector<std::string> files;
};

/// Creates a new keystore; refuses a DIR that already holds one (SecurityError naming ca.cert.pem).
KeystoreReport init_keystore(const KeystoreOptions& opt);

/// (Re-)issues NAME's key, certificate and signed permissions with the keystore's CA: how a key is
/// rotated. The previous certificate stays valid until revoked (revoke_identity) or expired.
void issue_identity(const std::string& dir, const std::string& name, Role role, const Validity& v,
                    const DomainRange& domains = {});

/// Adds NAME's current certificate to crl.pem (signed by the CA). Participants that load the CRL
/// (every PERAL participant does when crl.pem exists) refuse it from then on.
std::uint64_t revoke_identity(const std::string& dir, const std::string& name);

/// The DDS Security documents, unsigned (the signed files wrap exactly this text).
std::string governance_xml(const DomainRange& domains);
std::string permissions_xml(const std::string& subject, Role role, const Validity& v,
                            const DomainRange& domains);

/// "YYYY-MM-DDTHH:MM:SS" (UTC), the permissions grant's date format; parse returns -1 on error.
std::string iso_utc(std::time_t t);
std::time_t parse_iso_utc(const std::string& s);

}  // namespace peral::security
