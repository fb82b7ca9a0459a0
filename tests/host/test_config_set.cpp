// `--set host.KEY=VALUE`: applied to the YAML tree before parsing, so the host section gets the
// file's checks, and every error names the --set that caused it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "peral/host/host_config.hpp"

using peral::host::ConfigProblem;
using peral::host::load_host_config;

namespace {

std::string file_with(const std::string& host) {
  auto dir =
      std::filesystem::temp_directory_path() / ("peral_cfg_set_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto p = dir / "h.yaml";
  std::ofstream(p) << host << "components:\n  - {name: tx, type: talker, params: {rate: 5}}\n";
  return p.string();
}

// The error of loading `host` with `sets` ("" when it loaded).
std::string error_of(const std::string& host, const std::vector<std::string>& sets) {
  try {
    load_host_config(file_with(host), sets);
  } catch (const ConfigProblem& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ConfigSet, HostValuesReplaceTheFilesAndNestedMapsAreMade) {
  auto cfg = load_host_config(file_with("host: {name: a, clock: sim, pace: 0, domain_id: 7}\n"),
                              {"host.pace=1", "host.domain_id=9", "host.dds.localhost_only=true",
                               "tx.rate=42", "host.name=b"});
  EXPECT_EQ(cfg.pace, 1.0);
  EXPECT_EQ(cfg.domain_id, 9);
  EXPECT_EQ(cfg.name, "b");
  EXPECT_TRUE(cfg.dds.localhost_only);
  EXPECT_TRUE(cfg.dds.udp);  // the rest of the (new) dds map keeps its defaults
  EXPECT_EQ(cfg.components.at(0).params["rate"].as<double>(), 42.0);
  // A set below an existing map keeps the file's siblings; the last of two sets wins.
  cfg = load_host_config(file_with("host:\n  dds: {shared_memory: false, peers: [10.0.0.7]}\n"),
                         {"host.dds.localhost_only=true", "host.pace=2", "host.pace=3"});
  EXPECT_TRUE(cfg.dds.localhost_only);
  EXPECT_FALSE(cfg.dds.shared_memory);
  EXPECT_EQ(cfg.dds.peers, std::vector<std::string>{"10.0.0.7"});
  EXPECT_EQ(cfg.pace, 3.0);
  // No host section at all in the file.
  cfg = load_host_config(file_with(""), {"host.clock=sim", "host.seed=5"});
  EXPECT_TRUE(cfg.sim_clock);
  EXPECT_EQ(cfg.seed, 5u);
}

TEST(ConfigSet, ErrorsNameTheSetAndTheKey) {
  auto e = error_of("host: {pace: 0}\n", {"host.pace=fast"});
  EXPECT_NE(e.find("--set host.pace=fast: host.pace: expected double, got 'fast'"),
            std::string::npos)
      << e;
  e = error_of("host: {pace: 0}\n", {"host.pace=1e9"});
  EXPECT_NE(e.find("--set host.pace=1e9: host.pace:"), std::string::npos) << e;
  EXPECT_NE(e.find("10000"), std::string::npos) << e;  // the range [0, 1e4]
  e = error_of("host: {pace: 0}\n", {"host.pase=1"});
  EXPECT_NE(e.find("--set host.pase=1: host.pase: unknown key (did you mean 'pace'?)"),
            std::string::npos)
      << e;
  e = error_of("", {"host.domain_id=300"});
  EXPECT_NE(e.find("--set host.domain_id=300: host.domain_id: must be in 0..232"),
            std::string::npos)
      << e;
  e = error_of("", {"host.dds.udpp=false"});
  EXPECT_NE(e.find("--set host.dds.udpp=false: host.dds.udpp: unknown key (did you mean 'udp'?)"),
            std::string::npos)
      << e;
  e = error_of("", {"host.clock=wall"});
  EXPECT_NE(e.find("--set host.clock=wall: host.clock: 'wall' is not valid; valid: system, sim"),
            std::string::npos)
      << e;
  // A whole subtree from the command line is checked the same way, duplicate keys included.
  e = error_of("", {"host.dds={udp: true, udp: false}"});
  EXPECT_NE(e.find("--set host.dds={udp: true, udp: false}: host.dds.udp: duplicate key"),
            std::string::npos)
      << e;
  e = error_of("", {"host.dds={udp: maybe}"});
  EXPECT_NE(e.find("--set host.dds={udp: maybe}: host.dds.udp: expected bool"), std::string::npos)
      << e;
}

TEST(ConfigSet, ProblemsOfTheFileAndASetTogetherNameBoth) {
  // The file turns shared memory off, the set UDP: the error is the file's dds map, with the set.
  auto e = error_of("host:\n  dds: {shared_memory: false}\n", {"host.dds.udp=false"});
  EXPECT_NE(e.find("h.yaml:2 (with --set host.dds.udp=false): host.dds: udp and shared_memory "
                   "cannot both be false"),
            std::string::npos)
      << e;
  // Descending into a value that is not a map.
  e = error_of("host:\n  dds: false\n", {"host.dds.udp=false"});
  EXPECT_NE(e.find("--set host.dds.udp=false: host.dds is 'false' in "), std::string::npos) << e;
  EXPECT_NE(e.find("h.yaml:2, not a map"), std::string::npos) << e;
  // A file problem elsewhere is still the file's.
  e = error_of("host: {clock: wall}\n", {"host.pace=1"});
  EXPECT_NE(e.find("h.yaml:1: host.clock:"), std::string::npos) << e;
}

TEST(ConfigSet, MalformedAssignmentsAreRefused) {
  for (std::string bad : {"host.=1", "host=1", "host.pace", "host..pace=1", "host.pace.=1"}) {
    auto e = error_of("", {bad});
    EXPECT_NE(e.find("--set " + bad + ": expected "), std::string::npos) << bad << ": " << e;
    EXPECT_NE(e.find("host.KEY=VALUE"), std::string::npos) << bad << ": " << e;
  }
  auto e = error_of("", {"host.dds={udp: [}"});
  EXPECT_NE(e.find("value is not valid YAML"), std::string::npos) << e;
  // A component param set for a component that does not exist: listed ones in the message.
  e = error_of("", {"tz.rate=1"});
  EXPECT_NE(e.find("no component named 'tz' (did you mean 'tx'?)"), std::string::npos) << e;
}

TEST(ConfigSet, RelativePathsOfASetAreFromTheCurrentDirectory) {
  const auto file = file_with("host: {profile: p.json}\n");
  const auto dir = std::filesystem::path(file).parent_path();
  auto cfg = load_host_config(file);
  EXPECT_EQ(cfg.profile.path, (dir / "p.json").string());
  cfg = load_host_config(file, {"host.profile=out/q.json", "host.security={dir: keys}"});
  EXPECT_EQ(cfg.profile.path, (std::filesystem::current_path() / "out/q.json").string());
  EXPECT_EQ(cfg.dds.security.dir, (std::filesystem::current_path() / "keys").string());
}
