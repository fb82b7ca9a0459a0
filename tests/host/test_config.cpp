// Config errors: each names file, line, key and what would be valid.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <utility>
#include <vector>

#include "peral/host/host.hpp"
#include "peral/host/plugin_loader.hpp"

using peral::host::ConfigProblem;
using peral::host::Host;
using peral::host::load_host_config;

namespace {

std::string write_tmp(const std::string& name, const std::string& text) {
  auto dir = std::filesystem::temp_directory_path() / ("peral_cfg_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

// Parse + configure (dry run) and return the error text ("" when it passed).
std::string error_of(const std::string& yaml) {
  auto f = write_tmp("c.yaml", yaml);
  try {
    auto cfg = load_host_config(f);
    cfg.plugin_path = {PERAL_PLUGIN_DIR, PERAL_TEST_PLUGIN_DIR};
    Host h(cfg);
    h.configure(true);
  } catch (const ConfigProblem& e) {
    return e.what();
  }
  return "";
}

const char* kHead = "host: {name: t, clock: sim, dds: false}\ncomponents:\n";

// The component types a YAML text names (`type: X`) that are not on the plugin path: a build of
// some areas only (PERAL_AREAS) has no plugins of the others, and those cases are skipped.
std::vector<std::string> missing_plugins(const std::string& yaml) {
  static const auto built =
      peral::host::PluginLoader({PERAL_PLUGIN_DIR, PERAL_TEST_PLUGIN_DIR}).available();
  std::vector<std::string> missing;
  static const std::regex type_re("type: ([A-Za-z0-9_]+)");
  for (std::sregex_iterator it(yaml.begin(), yaml.end(), type_re), end; it != end; ++it) {
    const std::string t = (*it)[1];
    if (std::find(built.begin(), built.end(), t) == built.end() &&
        std::find(missing.begin(), missing.end(), t) == missing.end())
      missing.push_back(t);
  }
  return missing;
}

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

// Why a test of these component types cannot run here ("" when all are built).
std::string not_built(std::initializer_list<const char*> types) {
  std::string yaml;
  for (const char* t : types) yaml += std::string("type: ") + t + "\n";
  const auto m = missing_plugins(yaml);
  return m.empty() ? "" : "component types not built (PERAL_AREAS): " + joined(m);
}

}  // namespace

TEST(Config, ValidConfigPasses) {
  if (const auto why = not_built({"talker"}); !why.empty()) GTEST_SKIP() << why;
  EXPECT_EQ(error_of(std::string(kHead) + "  - {name: a, type: talker}\n"), "");
}

TEST(Config, UnknownComponentTypeListsAvailable) {
  if (const auto why = not_built({"talker", "listener"}); !why.empty()) GTEST_SKIP() << why;
  auto e = error_of(std::string(kHead) + "  - {name: a, type: talkr}\n");
  EXPECT_NE(e.find("c.yaml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown component type 'talkr'"), std::string::npos) << e;
  EXPECT_NE(e.find("talker"), std::string::npos) << e;
  EXPECT_NE(e.find("listener"), std::string::npos) << e;
}

TEST(Config, UnknownParamSuggestsClosest) {
  if (const auto why = not_built({"talker"}); !why.empty()) GTEST_SKIP() << why;
  auto e =
      error_of(std::string(kHead) + "  - name: a\n    type: talker\n    params:\n      rte: 5\n");
  EXPECT_NE(e.find("c.yaml:6"), std::string::npos) << e;
  EXPECT_NE(e.find("params.rte"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'rate'"), std::string::npos) << e;
}

TEST(Config, WrongTypeNamesExpectedType) {
  if (const auto why = not_built({"talker"}); !why.empty()) GTEST_SKIP() << why;
  auto e = error_of(std::string(kHead) +
                    "  - name: a\n    type: talker\n    params:\n      rate: fast\n");
  EXPECT_NE(e.find("c.yaml:6"), std::string::npos) << e;
  EXPECT_NE(e.find("expected double"), std::string::npos) << e;
  EXPECT_NE(e.find("fast"), std::string::npos) << e;
}

TEST(Config, ComponentValidationErrorNamesKey) {
  if (const auto why = not_built({"talker"}); !why.empty()) GTEST_SKIP() << why;
  auto e = error_of(std::string(kHead) + "  - name: a\n    type: talker\n    params: {rate: -1}\n");
  EXPECT_NE(e.find("params.rate"), std::string::npos) << e;
  EXPECT_NE(e.find("must be in [0.001, 10000] Hz, got -1"), std::string::npos) << e;
}

namespace {
// The error of configuring `yaml` for real (what `peral run` does before running) and in a dry
// run (`peral check`): one validation path means the two are the same.
std::pair<std::string, std::string> run_and_check_errors(const std::string& yaml) {
  auto f = write_tmp("c.yaml", yaml);
  std::string errs[2];
  for (int dry = 0; dry < 2; ++dry) {
    try {
      auto cfg = load_host_config(f);
      cfg.plugin_path = {PERAL_PLUGIN_DIR, PERAL_TEST_PLUGIN_DIR};
      Host h(cfg);
      h.configure(dry == 1);
    } catch (const ConfigProblem& e) {
      errs[dry] = e.what();
    }
  }
  return {errs[0], errs[1]};
}
}  // namespace

// Issue 13: values `peral check` used to accept (or only `run` refused), each an error with
// file:line:key in both.
TEST(Config, CheckRefusesWhatRunRefusesWithFileLineKey) {
  struct Case {
    std::string yaml, where, what;
  };
  const std::string comp = "components:\n  - name: a\n";
  const std::vector<Case> cases = {
      {std::string(kHead) + "  - name: a\n    type: talker\n    params:\n      rate: 1e12\n",
       "c.yaml:6: components.a.params.rate", "must be in [0.001, 10000] Hz, got 1e+12"},
      {std::string(kHead) + "  - name: a\n    type: talker\n    params:\n      rate: 1e-12\n",
       "c.yaml:6: components.a.params.rate", "got 1e-12"},
      {std::string(kHead) + "  - name: a\n    type: talker\n    params:\n      size: -3\n",
       "c.yaml:6: components.a.params.size", "must be in [0, 6.71089e+07] bytes, got -3"},
      {"host: {name: t, clock: sim, dds: false, pace: -3}\n" + comp + "    type: talker\n",
       "c.yaml:1: host.pace", "must be in [0, 10000] x real time, got -3"},
      {"host: {name: t, clock: sim, dds: false, clock_period: .nan}\n" + comp +
           "    type: talker\n",
       "c.yaml:1: host.clock_period", "NaN is not a valid value"},
      {std::string(kHead) + "  - name: a\n    type: lidar_ingest\n    params:\n      voxel: -1\n",
       "c.yaml:6: components.a.params.voxel", "must be in [0, 100] m, got -1"},
      {std::string(kHead) + "  - name: a\n    type: lidar_ingest\n    params:\n      blind: .nan\n",
       "c.yaml:6: components.a.params.blind", "NaN is not a valid value"},
      {std::string(kHead) + "  - name: a\n    type: planner\n    params:\n      speed: -0.5\n",
       "c.yaml:6: components.a.params.speed", "must be in (0, 2] m/s, got -0.5"},
      {std::string(kHead) + "  - name: a\n    type: planner\n    params:\n      shape: file\n      "
                            "file: /nonexistent.csv\n",
       "components.a.params.file", "nonexistent.csv"},  // run used to be the only one to read it
      {std::string(kHead) +
           "  - name: a\n    type: talker\n    params:\n      rate: 5\n      rate: 6\n",
       "c.yaml:7: components[0].params.rate", "duplicate key (first given at line 6)"},
      {"host: {name: t, clock: sim, dds: false}\nhost: {name: u}\ncomponents: []\n",
       "c.yaml:2: host", "duplicate key (first given at line 1)"},
      {std::string(kHead) + "  - {name: r, type: test_required}\n", "components.r.params.path",
       "missing required value"},
      // Session 4: the hand-written bounds of sim, controller, odometry, livox_replay and soak
      // became Ranges; sim loads its world and creates its timers in dry runs too.
      {std::string(kHead) + "  - name: a\n    type: sim\n    params:\n      imu_rate: 1e12\n",
       "c.yaml:6: components.a.params.imu_rate", "must be in [1, 10000] Hz, got 1e+12"},
      {std::string(kHead) + "  - name: a\n    type: sim\n    params:\n      dynamics_rate: 1e12\n",
       "c.yaml:6: components.a.params.dynamics_rate", "must be in [10, 100000] Hz, got 1e+12"},
      {std::string(kHead) +
           "  - name: a\n    type: sim\n    params:\n      points_per_second: 1e15\n",
       "c.yaml:6: components.a.params.points_per_second", "must be in (0, 2e+06] 1/s, got 1e+15"},
      {std::string(kHead) + "  - name: a\n    type: sim\n    params:\n      world: " +
           write_tmp("bad_world.yaml", "floor: {height: [1, 2}\n") + "\n",
       "c.yaml:6: components.a.params.world", "bad_world.yaml"},  // run used to be the only one
      {std::string(kHead) + "  - name: a\n    type: controller\n    params:\n      rate: 5\n",
       "c.yaml:6: components.a.params.rate", "must be in [10, 1000] Hz, got 5"},
      {std::string(kHead) +
           "  - name: a\n    type: controller\n    params:\n      envelope_share: 0\n",
       "c.yaml:6: components.a.params.envelope_share", "must be in (0, 1], got 0"},
      {std::string(kHead) + "  - name: a\n    type: odometry\n    params:\n      knn: 9\n",
       "c.yaml:6: components.a.params.knn", "must be in [3, 8] points, got 9"},
      {std::string(kHead) +
           "  - name: a\n    type: odometry\n    params:\n      map_resolution: 0\n",
       "c.yaml:6: components.a.params.map_resolution", "must be in [0.01, 100] m, got 0"},
      {std::string(kHead) + "  - name: a\n    type: livox_replay\n    params:\n      loss: 1\n",
       "c.yaml:6: components.a.params.loss", "must be in [0, 1), got 1"},
      {std::string(kHead) +
           "  - name: a\n    type: livox_replay\n    params:\n      dest_ip: robot.local\n",
       "c.yaml:6: components.a.params.dest_ip", "is not an IPv4 address"},
      {std::string(kHead) +
           "  - name: a\n    type: soak_monitor\n    params:\n      report_period: 0\n",
       "c.yaml:6: components.a.params.report_period", "must be in [0.1, 86400] s, got 0"},
      {std::string(kHead) +
           "  - name: a\n    type: drive_board_emulator\n    params:\n      link: /tmp/x\n"
           "      lag: 5\n",
       "c.yaml:7: components.a.params.lag", "must be in (0, 5) s, got 5"},
      {std::string(kHead) +
           "  - name: a\n    type: serial_drive\n    params:\n      device: /dev/null\n"
           "      baud: 12345\n",
       "c.yaml:7: components.a.params.baud", "unsupported baud rate 12345"},
  };
  std::vector<std::string> skipped;
  for (const auto& c : cases) {
    if (const auto m = missing_plugins(c.yaml); !m.empty()) {
      for (const auto& t : m)
        if (std::find(skipped.begin(), skipped.end(), t) == skipped.end()) skipped.push_back(t);
      continue;
    }
    const auto [run, check] = run_and_check_errors(c.yaml);
    EXPECT_EQ(run, check) << c.yaml;
    EXPECT_NE(check.find(c.where + ": "), std::string::npos) << check << "\n--- for ---\n"
                                                             << c.yaml;
    EXPECT_NE(check.find(c.what), std::string::npos) << check << "\n--- for ---\n" << c.yaml;
  }
  // Bounds include their documented edges; infinities only where a bound allows them.
  if (missing_plugins("type: talker").empty()) {
    EXPECT_EQ(run_and_check_errors(std::string(kHead) +
                                   "  - {name: a, type: talker, params: {rate: 10000}}\n")
                  .second,
              "");
    EXPECT_NE(run_and_check_errors(std::string(kHead) +
                                   "  - {name: a, type: talker, params: {rate: .inf}}\n")
                  .second,
              "");
  }
  // After the cases that ran: a test with a failure stays failed.
  if (!skipped.empty())
    GTEST_SKIP() << "cases of component types not built (PERAL_AREAS) skipped: " << joined(skipped);
}

// `peral check` itself: the message on stderr, exit code 2.
TEST(Config, CheckCommandExitsTwoWithTheLocation) {
  if (const auto why = not_built({"lidar_ingest"}); !why.empty()) GTEST_SKIP() << why;
  auto f = write_tmp(
      "bad.yaml",
      std::string(kHead) + "  - name: a\n    type: lidar_ingest\n    params:\n      blind: .nan\n");
  auto out = write_tmp("check.out", "");
  const int rc = std::system(
      (std::string(PERAL_BIN_DIR) + "/peral check " + f + " > " + out + " 2>&1").c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  std::ifstream in(out);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("bad.yaml:6: components.a.params.blind: NaN is not a valid value"),
            std::string::npos)
      << text;
}

TEST(Config, MissingRequiredParam) {
  // `run` and `check` both enforce required values (only `components describe` does not).
  auto f = write_tmp("r.yaml", std::string(kHead) + "  - {name: r, type: test_required}\n");
  auto cfg = load_host_config(f);
  cfg.plugin_path = {PERAL_PLUGIN_DIR, PERAL_TEST_PLUGIN_DIR};
  Host h(cfg);
  try {
    h.configure(false);
    FAIL() << "expected an error";
  } catch (const ConfigProblem& e) {
    std::string s = e.what();
    EXPECT_NE(s.find("params.path"), std::string::npos) << s;
    EXPECT_NE(s.find("missing required value"), std::string::npos) << s;
  }
}

TEST(Config, ChoiceParamListsChoices) {
  auto e = error_of(std::string(kHead) +
                    "  - {name: r, type: test_required, params: {path: x, mode: wild}}\n");
  EXPECT_NE(e.find("'wild' is not valid; valid: off, fixed, adaptive"), std::string::npos) << e;
}

TEST(Config, DuplicateNames) {
  auto e =
      error_of(std::string(kHead) + "  - {name: a, type: talker}\n  - {name: a, type: listener}\n");
  EXPECT_NE(e.find("c.yaml:4"), std::string::npos) << e;
  EXPECT_NE(e.find("duplicate component name 'a'"), std::string::npos) << e;
}

TEST(Config, UnknownHostKeyAndBadClock) {
  auto e = error_of("host: {nme: t}\ncomponents: []\n");
  EXPECT_NE(e.find("host.nme"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'name'"), std::string::npos) << e;
  e = error_of("host: {clock: wall}\ncomponents: []\n");
  EXPECT_NE(e.find("valid: system, sim"), std::string::npos) << e;
  e = error_of("host: {domain_id: 999}\ncomponents: []\n");
  EXPECT_NE(e.find("0..232"), std::string::npos) << e;
}

TEST(Config, SyntaxErrorAndMissingFile) {
  auto e = error_of("host: {name: t\ncomponents: [\n");
  EXPECT_NE(e.find("YAML syntax error"), std::string::npos) << e;
  EXPECT_THROW(load_host_config("/nonexistent/peral.yaml"), ConfigProblem);
  e = error_of("components:\n  - {name: a}\n");
  EXPECT_NE(e.find("components[0].type: missing required value"), std::string::npos) << e;
}

TEST(Config, OverrideSetsParamAndRejectsUnknownComponent) {
  auto f = write_tmp("o.yaml", std::string(kHead) + "  - {name: a, type: talker}\n");
  auto cfg = load_host_config(f);
  peral::host::apply_override(cfg, "a.rate=42");
  EXPECT_EQ(cfg.components[0].params["rate"].as<double>(), 42.0);
  try {
    peral::host::apply_override(cfg, "b.rate=1");
    FAIL();
  } catch (const ConfigProblem& e) {
    EXPECT_NE(std::string(e.what()).find("no component named 'b'"), std::string::npos);
  }
}

TEST(Config, BrokenPluginIsAClearError) {
  auto dir =
      std::filesystem::temp_directory_path() / ("peral_plugins_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "libperal_component_broken.so") << "not an ELF file";
  peral::host::HostConfig cfg;
  cfg.plugin_path = {dir.string()};
  cfg.dds.enabled = false;
  cfg.components.push_back({"b", "broken", YAML::Node(YAML::NodeType::Map), {}, 7});
  Host h(cfg);
  try {
    h.configure(true);
    FAIL();
  } catch (const ConfigProblem& e) {
    std::string s = e.what();
    EXPECT_NE(s.find("cannot load plugin"), std::string::npos) << s;
    EXPECT_NE(s.find(":7:"), std::string::npos) << s;
  }
}

// Issue 13 (fuzz_yaml): a key that is a list or a map made the host's key lookups throw yaml-cpp's
// "bad conversion" (no file, no key); ten lists of ten aliases each (433 bytes) expanded to 10^9
// nodes and hung `peral check`. Both are config problems with file:line:key now.
TEST(Config, NonScalarKeysAndAliasBombsAreConfigProblems) {
  auto e = error_of(std::string(kHead) +
                    "  - name: a\n    type: talker\n    params:\n      ? [1, 2]\n      : 3\n");
  EXPECT_NE(e.find("c.yaml:6: components[0].params.(key): a key must be a plain name"),
            std::string::npos)
      << e;
  e = error_of("host: {? {a: 1}: 2}\ncomponents: []\n");
  EXPECT_NE(e.find("c.yaml:1: host.(key): a key must be a plain name"), std::string::npos) << e;
  std::string bomb = "a: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 8; ++i) {
    bomb += "l" + std::to_string(i) + ": &l" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) bomb += (k ? ", *l" : "*l") + std::to_string(i - 1);
    bomb += "]\n";
  }
  e = error_of(bomb + "components: []\n");
  EXPECT_NE(e.find("c.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("more than 100000 YAML nodes with aliases expanded"), std::string::npos) << e;
  // An anchor used inside itself is a cycle (fuzz_yaml found it: a stack overflow).
  e = error_of("a: &l1 [x, *l1]\ncomponents: []\n");
  EXPECT_NE(e.find("c.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("nested deeper than 64 levels"), std::string::npos) << e;
  std::string deep = "a: ";
  for (int i = 0; i < 100; ++i) deep += "[";
  for (int i = 0; i < 100; ++i) deep += "]";
  e = error_of(deep + "\ncomponents: []\n");
  EXPECT_NE(e.find("nested deeper than 64 levels"), std::string::npos) << e;
}
