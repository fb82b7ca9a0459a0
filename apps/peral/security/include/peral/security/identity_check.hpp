#pragma once
// Everything a participant loads for DDS Security, checked before it is created: Fast DDS would
// refuse a bad file too, but with a log line that does not say which file or why. Each problem is
// a SecurityError naming the file: missing, unreadable, not PEM/S-MIME, expired or not yet valid,
// not signed by the CA (tampered, or from another keystore), revoked, key not matching, or a
// permissions grant that is not this identity's or is out of its validity.
#include <ctime>
#include <string>

namespace peral::security {

struct IdentityFiles {
  std::string identity;     ///< NAME (for messages)
  std::string ca_cert;      ///< identity CA = permissions CA
  std::string governance;   ///< signed governance (.p7s)
  std::string cert;         ///< this identity's certificate
  std::string key;          ///< its private key
  std::string permissions;  ///< its signed permissions (.p7s)
  std::string crl;          ///< revocation list; empty when the keystore has none
};

/// The files of identity NAME in keystore DIR (crl only when DIR/crl.pem exists).
IdentityFiles identity_files(const std::string& dir, const std::string& identity);

struct IdentitySummary {
  std::string subject;       ///< e.g. CN=robot
  std::time_t not_after{0};  ///< the earlier of the certificate's and the grant's end
};

/// Throws SecurityError for the first problem found.
IdentitySummary check_identity(const IdentityFiles& f, std::time_t now = std::time(nullptr));

}  // namespace peral::security
