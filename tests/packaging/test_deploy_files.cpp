// The deployment files (docker/Dockerfile, docker/compose.yaml, docker/peral-robot.service) can't
// be run here (no container engine, no systemd as PID 1), so this checks them statically against
// the repository: every config they name exists, every `peral` sub-command they run is one the
// built CLI accepts, the compose services build Dockerfile targets that exist, and the unit's
// state directory is where robot.yaml writes its map.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "process.hpp"

namespace fs = std::filesystem;
namespace {

const fs::path kSrc = PERAL_SOURCE_DIR;
const std::string kPeral = std::string(PERAL_BIN_DIR) + "/peral";

std::string read(const fs::path& p) {
  return peral::testing::slurp(p);
}

// "/usr/share/peral/config/X" (installed path) -> "config/X" in the repository.
void expect_installed_config_exists(const std::string& installed, const std::string& where) {
  const std::string prefix = "/usr/share/peral/";
  ASSERT_EQ(installed.rfind(prefix, 0), 0u)
      << where << ": config path not under " << prefix << ": " << installed;
  const fs::path repo = kSrc / installed.substr(prefix.size());
  EXPECT_TRUE(fs::exists(repo)) << where << " names " << installed << ", but " << repo
                                << " does not exist";
}

// `peral <sub> --help` must succeed: the image runs a command the CLI has.
void expect_cli_has(const std::string& sub, const std::string& where) {
  const fs::path log =
      fs::temp_directory_path() / ("peral_deploy_" + std::to_string(::getpid()) + ".log");
  const int rc = peral::testing::wait_exit(peral::testing::spawn({kPeral, sub, "--help"}, log));
  fs::remove(log);
  EXPECT_EQ(rc, 0) << where << " runs `peral " << sub << "`, which the built CLI does not accept";
}

std::vector<std::string> exec_words(const std::string& line) {
  std::vector<std::string> w;
  std::istringstream in(line);
  for (std::string s; in >> s;) w.push_back(s);
  return w;
}

}  // namespace

TEST(Deploy, DockerfileTargetsRunExistingCommandsAndConfigs) {
  const std::string df = read(kSrc / "docker/Dockerfile");
  ASSERT_FALSE(df.empty());
  for (const char* target : {"build", "runtime", "robot", "station"})
    EXPECT_TRUE(std::regex_search(df, std::regex(std::string("FROM [^\\n]+ AS ") + target + "\\b")))
        << "target " << target;
  // ENTRYPOINT ["/usr/bin/peral", "<sub>", "<config>"]
  std::regex ep(R"(ENTRYPOINT \[\"/usr/bin/peral\", \"([a-z]+)\"(?:, \"([^\"]+)\")?)");
  int n = 0;
  for (std::sregex_iterator it(df.begin(), df.end(), ep), end; it != end; ++it, ++n) {
    expect_cli_has((*it)[1], "Dockerfile");
    if ((*it)[2].matched && std::string((*it)[2]).find(".yaml") != std::string::npos)
      expect_installed_config_exists((*it)[2], "Dockerfile");
  }
  EXPECT_EQ(n, 3) << "robot, station and experiment (deploy/k8s) entry points";
  EXPECT_NE(df.find("COPY docker/packages.txt"), std::string::npos)
      << "build stage must use the one package list";
}

TEST(Deploy, ComposeServicesBuildExistingTargets) {
  const YAML::Node c = YAML::LoadFile((kSrc / "docker/compose.yaml").string());
  const std::string df = read(kSrc / "docker/Dockerfile");
  ASSERT_TRUE(c["services"]) << "compose.yaml has no services";
  for (const char* svc : {"robot", "station"}) {
    const YAML::Node s = c["services"][svc];
    ASSERT_TRUE(s) << "service " << svc;
    const std::string target = s["build"]["target"].as<std::string>();
    EXPECT_TRUE(std::regex_search(df, std::regex(" AS " + target + "\\b")))
        << svc << " builds missing target " << target;
    EXPECT_EQ(s["build"]["dockerfile"].as<std::string>(), "docker/Dockerfile");
    EXPECT_TRUE(fs::exists(kSrc / "docker" / s["build"]["context"].as<std::string>() /
                           "docker/Dockerfile"));
    EXPECT_EQ(s["network_mode"].as<std::string>(), "host")
        << svc << ": DDS discovery needs the host network";
    EXPECT_EQ(s["stop_signal"].as<std::string>(), "SIGINT") << svc << ": SIGINT flushes maps";
  }
}

TEST(Deploy, SystemdUnitRunsTheRobotConfigAndKeepsItsMap) {
  const std::string unit = read(kSrc / "docker/peral-robot.service");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(unit, m, std::regex(R"(\nExecStart=([^\n]+))")));
  const auto w = exec_words(m[1]);
  ASSERT_GE(w.size(), 3u);
  EXPECT_EQ(w[0], "/usr/bin/peral");
  expect_cli_has(w[1], "peral-robot.service");
  expect_installed_config_exists(w[2], "peral-robot.service");
  ASSERT_TRUE(std::regex_search(unit, m, std::regex(R"(\nStateDirectory=([^\n]+))")));
  const std::string state = "/var/lib/" + std::string(m[1]);
  const YAML::Node robot = YAML::LoadFile((kSrc / "config/robot.yaml").string());
  bool found = false;
  for (const auto& comp : robot["components"])
    if (comp["type"].as<std::string>() == "mapping" && comp["params"]["output"]) {
      found = true;
      EXPECT_EQ(comp["params"]["output"].as<std::string>().rfind(state + "/", 0), 0u)
          << "robot.yaml writes its map outside the unit's StateDirectory " << state;
    }
  EXPECT_TRUE(found) << "robot.yaml has no mapping output";
  EXPECT_NE(unit.find("Restart=on-failure"), std::string::npos);
  EXPECT_NE(unit.find("KillSignal=SIGINT"), std::string::npos);
}
