// security: DDS Security keystores (issue 16). init makes the CA, the identities and their signed
// documents; issue re-issues one identity (key rotation); revoke lists one in the CRL; check runs
// the same pre-flight check a participant runs before it starts.
#include <iostream>

#include "commands.hpp"
#include "peral/security/identity_check.hpp"
#include "peral/security/keystore.hpp"
#include "peral/security/security_error.hpp"

namespace peral::cli {
namespace {

struct SecurityArgs {
  std::string dir;
  std::vector<std::string> robots{"robot"};
  int days{365};
  std::string name;
  std::string role;
  std::string valid_from, valid_until;
  std::string identity;
};

template <class F>
int security_guarded(F&& body) {
  try {
    return body();
  } catch (const security::SecurityError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}

int init(const SecurityArgs& a) {
  return security_guarded([&] {
    security::KeystoreOptions o;
    o.dir = a.dir;
    o.robots = a.robots;
    o.days = a.days;
    auto r = security::init_keystore(o);
    std::cout << "keystore " << a.dir << " (CA prime256v1 ECDSA, valid " << a.days << " days):\n";
    for (auto& i : r.identities) std::cout << "  identity " << i << "\n";
    std::cout << "keep " << security::KeystorePaths::of(a.dir).ca_key
              << " off the robot; a participant needs ca.cert.pem, governance.p7s, crl.pem (if "
                 "any) and its identities/NAME/\n";
    return 0;
  });
}

security::Validity validity(const SecurityArgs& a) {
  if (a.valid_from.empty() && a.valid_until.empty())
    return security::Validity::days_from_now(a.days);
  security::Validity v = security::Validity::days_from_now(a.days);
  if (!a.valid_from.empty()) v.not_before = security::parse_iso_utc(a.valid_from);
  if (!a.valid_until.empty()) v.not_after = security::parse_iso_utc(a.valid_until);
  if (v.not_before < 0 || v.not_after < 0)
    throw security::SecurityError("",
                                  "--valid-from/--valid-until: expected YYYY-MM-DDTHH:MM:SS (UTC)");
  return v;
}

int issue(const SecurityArgs& a) {
  return security_guarded([&] {
    const auto v = validity(a);
    security::issue_identity(a.dir, a.name, security::parse_role(a.role), v);
    std::cout << "issued " << a.name << " (" << a.role << "), valid "
              << security::iso_utc(v.not_before) << " .. " << security::iso_utc(v.not_after)
              << " UTC: " << security::KeystorePaths::of(a.dir).identity(a.name).dir << "\n";
    return 0;
  });
}

int revoke(const SecurityArgs& a) {
  return security_guarded([&] {
    auto serial = security::revoke_identity(a.dir, a.name);
    std::cout << "revoked " << a.name << " (certificate serial " << serial << ") in "
              << security::KeystorePaths::of(a.dir).crl << "; copy it to every participant\n";
    return 0;
  });
}

int check(const SecurityArgs& a) {
  return security_guarded([&] {
    auto s = security::check_identity(security::identity_files(a.dir, a.identity));
    std::cout << a.identity << ": OK (" << s.subject << ", valid until "
              << security::iso_utc(s.not_after) << " UTC)\n";
    return 0;
  });
}

void add_security_commands(CLI::App& app, Exit& exit) {
  static SecurityArgs ia, sa, ra, ca;
  auto* sec =
      app.add_subcommand("security", "DDS Security keystores: init, issue (rotate), revoke, check");
  sec->require_subcommand(1);
  auto* i = sec->add_subcommand(
      "init",
      "Create a CA, identities (robots, station, teleop), signed governance and permissions");
  i->add_option("dir", ia.dir, "Keystore directory (created)")->required();
  i->add_option("--robots", ia.robots, "Robot identity names (default: robot)");
  i->add_option("--days", ia.days, "Validity of the CA, certificates and permissions [days]");
  i->callback([&exit] { exit.code = init(ia); });
  auto* s = sec->add_subcommand(
      "issue", "Issue a new key, certificate and permissions for NAME (key rotation)");
  s->add_option("dir", sa.dir, "Keystore directory")->required();
  s->add_option("name", sa.name, "Identity name")->required();
  s->add_option("--role", sa.role, "robot | station | teleop")->required();
  s->add_option("--days", sa.days, "Validity from now [days]");
  s->add_option("--valid-from", sa.valid_from,
                "Start of validity, YYYY-MM-DDTHH:MM:SS UTC (instead of now)");
  s->add_option("--valid-until", sa.valid_until,
                "End of validity, YYYY-MM-DDTHH:MM:SS UTC (instead of --days)");
  s->callback([&exit] { exit.code = issue(sa); });
  auto* r = sec->add_subcommand("revoke", "Revoke NAME's current certificate (adds it to crl.pem)");
  r->add_option("dir", ra.dir, "Keystore directory")->required();
  r->add_option("name", ra.name, "Identity name")->required();
  r->callback([&exit] { exit.code = revoke(ra); });
  auto* c =
      sec->add_subcommand("check", "Check an identity's files as a participant does at start");
  c->add_option("dir", ca.dir, "Keystore directory")->required();
  c->add_option("--identity", ca.identity, "Identity name")->required();
  c->callback([&exit] { exit.code = check(ca); });
}

}  // namespace
PERAL_CLI_COMMAND(add_security_commands)
}  // namespace peral::cli
