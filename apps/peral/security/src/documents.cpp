// The governance and permissions documents of the OMG DDS Security specification (1.1, 9.4.1.2
// and 9.4.1.3), element order as in its XSDs, for PERAL's three roles.
#include <cstdio>
#include <ctime>
#include <sstream>

#include "peral/security/keystore.hpp"
#include "peral/security/security_error.hpp"

namespace peral::security {

namespace {

// Topics that move the robot or change what it does: only a teleop identity may publish them,
// only a robot subscribes to them. Wire names carry the ROS 2 "rt/" prefix (dds_topic_name).
const char* const kCommandTopics[] = {"rt/cmd/manual", "rt/goal", "rt/map/save"};
const char* const kTeleopTopics[] = {"rt/cmd/manual", "rt/goal", "rt/diagnostics"};
// Every host publishes its own health on diagnostics, a station too.
const char* const kStationTopics[] = {"rt/diagnostics"};

std::string domains(const DomainRange& d) {
  return "<domains><id_range><min>" + std::to_string(d.min) + "</min><max>" +
         std::to_string(d.max) + "</max></id_range></domains>";
}
template <std::size_t N>
std::string topics(const char* const (&list)[N]) {
  std::string s = "<topics>";
  for (const char* t : list) s += std::string("<topic>") + t + "</topic>";
  return s + "</topics>";
}
const std::string kAll = "<topics><topic>rt/*</topic></topics>";

}  // namespace

Role parse_role(const std::string& s) {
  if (s == "robot") return Role::Robot;
  if (s == "station") return Role::Station;
  if (s == "teleop") return Role::Teleop;
  throw SecurityError("", "role '" + s + "' is not valid; valid: robot, station, teleop");
}

const char* to_string(Role r) {
  switch (r) {
    case Role::Robot:
      return "robot";
    case Role::Station:
      return "station";
    case Role::Teleop:
      return "teleop";
  }
  return "?";
}

std::string iso_utc(std::time_t t) {
  std::tm tm{};
  ::gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

std::time_t parse_iso_utc(const std::string& s) {
  std::tm tm{};
  int y, mo, d, h, mi, sec;
  char tail = 0;
  if (std::sscanf(s.c_str(), "%4d-%2d-%2dT%2d:%2d:%2d%c", &y, &mo, &d, &h, &mi, &sec, &tail) < 6)
    return -1;
  if (tail != 0 && tail != 'Z') return -1;
  if (mo < 1 || mo > 12 || d < 1 || d > 31 || h > 23 || mi > 59 || sec > 60) return -1;
  tm.tm_year = y - 1900;
  tm.tm_mon = mo - 1;
  tm.tm_mday = d;
  tm.tm_hour = h;
  tm.tm_min = mi;
  tm.tm_sec = sec;
  return ::timegm(&tm);
}

Validity Validity::days_from_now(int days) {
  const std::time_t now = std::time(nullptr);
  return {now - 60, now + static_cast<std::time_t>(days) * 86400};  // a minute back: clock skew
}

std::string governance_xml(const DomainRange& d) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
       "<!-- PERAL governance: only authenticated participants join; discovery and liveliness are\n"
       "     encrypted; every topic needs a permissions grant to be read or written; payloads are\n"
       "     encrypted (AES-GCM), submessages signed (GMAC). -->\n"
       "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
       "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
       "omg_shared_ca_governance.xsd\">\n"
       "  <domain_access_rules>\n"
       "    <domain_rule>\n"
       "      "
    << domains(d)
    << "\n"
       "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
       "      <enable_join_access_control>true</enable_join_access_control>\n"
       "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
       "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
       "      <rtps_protection_kind>NONE</rtps_protection_kind>\n"
       "      <topic_access_rules>\n"
       "        <topic_rule>\n"
       "          <topic_expression>*</topic_expression>\n"
       "          <enable_discovery_protection>true</enable_discovery_protection>\n"
       "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
       "          <enable_read_access_control>true</enable_read_access_control>\n"
       "          <enable_write_access_control>true</enable_write_access_control>\n"
       "          <metadata_protection_kind>SIGN</metadata_protection_kind>\n"
       "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
       "        </topic_rule>\n"
       "      </topic_access_rules>\n"
       "    </domain_rule>\n"
       "  </domain_access_rules>\n"
       "</dds>\n";
  return x.str();
}

std::string permissions_xml(const std::string& subject, Role role, const Validity& v,
                            const DomainRange& d) {
  std::ostringstream x;
  const std::string dom = domains(d);
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
       "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
       "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
       "omg_shared_ca_permissions.xsd\">\n"
       "  <permissions>\n"
       "    <grant name=\""
    << to_string(role) << "_" << subject.substr(subject.find('=') + 1)
    << "\">\n"
       "      <subject_name>"
    << subject
    << "</subject_name>\n"
       "      <validity><not_before>"
    << iso_utc(v.not_before) << "</not_before><not_after>" << iso_utc(v.not_after)
    << "</not_after></validity>\n";
  // Rules apply in order; the first that matches a (topic, publish|subscribe) decides.
  switch (role) {
    case Role::Robot:
      x << "      <allow_rule>" << dom << "<subscribe>" << topics(kCommandTopics)
        << "</subscribe></allow_rule>\n"
        << "      <deny_rule>" << dom << "<publish>" << topics(kCommandTopics)
        << "</publish></deny_rule>\n"
        << "      <allow_rule>" << dom << "<publish>" << kAll << "</publish></allow_rule>\n";
      break;
    case Role::Station:
      x << "      <allow_rule>" << dom << "<publish>" << topics(kStationTopics)
        << "</publish></allow_rule>\n"
        << "      <deny_rule>" << dom << "<publish>" << kAll << "</publish></deny_rule>\n"
        << "      <allow_rule>" << dom << "<subscribe>" << kAll << "</subscribe></allow_rule>\n";
      break;
    case Role::Teleop:
      x << "      <allow_rule>" << dom << "<publish>" << topics(kTeleopTopics)
        << "</publish><subscribe>" << kAll << "</subscribe></allow_rule>\n";
      break;
  }
  x << "      <default>DENY</default>\n"
       "    </grant>\n"
       "  </permissions>\n"
       "</dds>\n";
  return x.str();
}

}  // namespace peral::security
