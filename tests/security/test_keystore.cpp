// The keystore and the pre-flight check, without DDS: a fresh keystore passes; each way a file can
// be unusable (missing, tampered, from another CA, expired, not yet valid, revoked, key of someone
// else, permissions of someone else) is a SecurityError that names that file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "peral/security/identity_check.hpp"
#include "peral/security/keystore.hpp"
#include "peral/security/security_error.hpp"

namespace fs = std::filesystem;
using namespace peral::security;

namespace {

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
void write(const fs::path& p, const std::string& s) {
  std::ofstream(p, std::ios::binary) << s;
}

class Keystore : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("peral_keystore_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    KeystoreOptions o;
    o.dir = (root_ / "ks").string();
    o.robots = {"robot1", "robot2"};
    o.days = 30;
    report_ = init_keystore(o);
    o.dir = (root_ / "other").string();
    init_keystore(o);
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  // A fresh copy of the main keystore to damage.
  fs::path copy(const std::string& name) {
    fs::path d = root_ / name;
    fs::remove_all(d);
    fs::copy(root_ / "ks", d, fs::copy_options::recursive);
    return d;
  }
  // The SecurityError message of checking `identity` in `dir` ("" when it passes).
  static std::string problem(const fs::path& dir, const std::string& identity) {
    try {
      check_identity(identity_files(dir.string(), identity));
      return "";
    } catch (const SecurityError& e) {
      return e.what();
    }
  }
  static fs::path root_;
  static KeystoreReport report_;
};
fs::path Keystore::root_;
KeystoreReport Keystore::report_;

}  // namespace

TEST_F(Keystore, InitMakesEveryIdentityAndTheyPass) {
  EXPECT_EQ(report_.identities.size(), 4u);
  for (auto id : {"robot1", "robot2", "station", "teleop"})
    EXPECT_EQ(problem(root_ / "ks", id), "") << id;
  auto s = check_identity(identity_files((root_ / "ks").string(), "robot1"));
  EXPECT_EQ(s.subject, "CN=robot1");
  EXPECT_NEAR(static_cast<double>(s.not_after - std::time(nullptr)), 30 * 86400.0, 120.0);
  // The CA key is private to its owner.
  auto perms = fs::status(root_ / "ks/private/ca.key.pem").permissions();
  EXPECT_EQ(perms & (fs::perms::group_all | fs::perms::others_all), fs::perms::none);
  EXPECT_THROW(init_keystore({(root_ / "ks").string(), {"robot"}, 30, {}}), SecurityError)
      << "refuses to overwrite";
}

TEST_F(Keystore, PermissionsMatchTheRoles) {
  const std::string robot = read(root_ / "ks/identities/robot1/permissions.xml");
  const std::string station = read(root_ / "ks/identities/station/permissions.xml");
  const std::string teleop = read(root_ / "ks/identities/teleop/permissions.xml");
  // robot: commands only as a subscriber, denied as a publisher before the general allow.
  EXPECT_LT(robot.find("<deny_rule>"), robot.find("<publish><topics><topic>rt/*</topic>"));
  EXPECT_NE(robot.find("<subscribe><topics><topic>rt/cmd/manual</topic><topic>rt/goal</"
                       "topic><topic>rt/map/save</topic>"),
            std::string::npos);
  EXPECT_NE(station.find("<deny_rule><domains><id_range><min>0</min><max>232</max></id_range></"
                         "domains><publish><topics><topic>rt/*"),
            std::string::npos);
  // station publishes only its own health (every host does), before the deny of everything else
  EXPECT_LT(station.find("<publish><topics><topic>rt/diagnostics</topic></topics></publish>"),
            station.find("<deny_rule>"));
  EXPECT_EQ(station.find("cmd/manual"), std::string::npos);
  EXPECT_NE(teleop.find("<publish><topics><topic>rt/cmd/manual</topic><topic>rt/goal</"
                        "topic><topic>rt/diagnostics</topic></topics></publish>"),
            std::string::npos);
  const std::string gov = read(root_ / "ks/governance.xml");
  EXPECT_NE(gov.find("<allow_unauthenticated_participants>false"), std::string::npos);
  EXPECT_NE(gov.find("<data_protection_kind>ENCRYPT"), std::string::npos);
}

TEST_F(Keystore, MissingFileIsNamed) {
  auto d = copy("missing");
  fs::remove(d / "identities/station/key.pem");
  auto p = problem(d, "station");
  EXPECT_NE(p.find((d / "identities/station/key.pem").string() + ": not found"), std::string::npos)
      << p;
  EXPECT_NE(problem(d, "nobody").find("no identity 'nobody'"), std::string::npos);
}

TEST_F(Keystore, TamperedPermissionsAreRejected) {
  auto d = copy("tampered");
  const fs::path f = d / "identities/station/permissions.p7s";
  std::string s = read(f);
  // The station grants itself publishing: the clear-signed text no longer matches its signature.
  auto at = s.find("<deny_rule>");
  ASSERT_NE(at, std::string::npos);
  s.replace(at, 11, "<allow_rule");
  auto end = s.find("</deny_rule>", at);
  ASSERT_NE(end, std::string::npos);
  s.replace(end, 12, "</allow_rule>");
  write(f, s);
  auto p = problem(d, "station");
  EXPECT_NE(p.find(f.string() + ": signature does not verify"), std::string::npos) << p;
}

TEST_F(Keystore, TamperedGovernanceIsRejected) {
  auto d = copy("tampered_gov");
  const fs::path f = d / "governance.p7s";
  std::string s = read(f);
  auto at = s.find("<allow_unauthenticated_participants>false");
  ASSERT_NE(at, std::string::npos);
  s.replace(at, 41, "<allow_unauthenticated_participants>true");
  write(f, s);
  auto p = problem(d, "robot1");
  EXPECT_NE(p.find(f.string() + ": signature does not verify"), std::string::npos) << p;
}

TEST_F(Keystore, FilesOfAnotherCaAreRejected) {
  auto d = copy("foreign");
  fs::copy_file(root_ / "other/identities/station/permissions.p7s",
                d / "identities/station/permissions.p7s", fs::copy_options::overwrite_existing);
  auto p = problem(d, "station");
  EXPECT_NE(p.find("identities/station/permissions.p7s: signature does not verify against the CA"),
            std::string::npos)
      << p;
  auto d2 = copy("foreign_cert");
  fs::copy_file(root_ / "other/identities/station/cert.pem", d2 / "identities/station/cert.pem",
                fs::copy_options::overwrite_existing);
  p = problem(d2, "station");
  EXPECT_NE(p.find("identities/station/cert.pem: not a valid certificate of the CA"),
            std::string::npos)
      << p;
}

TEST_F(Keystore, SomeoneElsesKeyOrPermissionsAreRejected) {
  auto d = copy("swapped");
  fs::copy_file(d / "identities/teleop/key.pem", d / "identities/station/key.pem",
                fs::copy_options::overwrite_existing);
  auto p = problem(d, "station");
  EXPECT_NE(p.find("identities/station/key.pem: is not the private key of"), std::string::npos)
      << p;
  auto d2 = copy("swapped_perm");
  fs::copy_file(d2 / "identities/teleop/permissions.p7s", d2 / "identities/station/permissions.p7s",
                fs::copy_options::overwrite_existing);
  p = problem(d2, "station");
  EXPECT_NE(p.find("identities/station/permissions.p7s: no grant for CN=station"),
            std::string::npos)
      << p;
}

TEST_F(Keystore, ExpiredAndNotYetValidIdentities) {
  auto d = copy("expired");
  issue_identity(d.string(), "robot1", Role::Robot,
                 {parse_iso_utc("2020-01-01T00:00:00"), parse_iso_utc("2021-01-01T00:00:00")});
  auto p = problem(d, "robot1");
  EXPECT_NE(p.find("identities/robot1/cert.pem: the certificate of 'robot1' expired on "
                   "2021-01-01T00:00:00 UTC"),
            std::string::npos)
      << p;
  const std::time_t now = std::time(nullptr);
  issue_identity(d.string(), "robot2", Role::Robot, {now + 86400, now + 2 * 86400});
  p = problem(d, "robot2");
  EXPECT_NE(p.find("is not valid before"), std::string::npos) << p;
  // A grant checked on its own dates too (certificate still valid at that instant).
  EXPECT_THROW(check_identity(identity_files((root_ / "ks").string(), "teleop"), now + 40 * 86400),
               SecurityError);
}

TEST_F(Keystore, RevokedIdentityIsRejectedAndRotationIssuesAFreshOne) {
  auto d = copy("revoked");
  revoke_identity(d.string(), "teleop");
  auto p = problem(d, "teleop");
  EXPECT_NE(p.find("identities/teleop/cert.pem: revoked"), std::string::npos) << p;
  EXPECT_EQ(problem(d, "station"), "") << "others unaffected by the CRL";
  // Rotation: a new key and certificate for the name; the revoked serial stays revoked.
  const std::string old_cert = read(d / "identities/teleop/cert.pem");
  issue_identity(d.string(), "teleop", Role::Teleop, Validity::days_from_now(10));
  EXPECT_NE(read(d / "identities/teleop/cert.pem"), old_cert);
  EXPECT_EQ(problem(d, "teleop"), "");
  // A CRL changed by hand no longer verifies.
  std::string crl = read(d / "crl.pem");
  crl[crl.size() / 2] = crl[crl.size() / 2] == 'A' ? 'B' : 'A';
  write(d / "crl.pem", crl);
  EXPECT_NE(problem(d, "station"), "");
}

TEST(KeystoreDates, IsoRoundTrip) {
  EXPECT_EQ(iso_utc(parse_iso_utc("2026-12-15T13:05:00")), "2026-12-15T13:05:00");
  EXPECT_EQ(parse_iso_utc("2026-13-01T00:00:00"), -1);
  EXPECT_EQ(parse_iso_utc("yesterday"), -1);
}
