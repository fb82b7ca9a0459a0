// Config errors: each names file, line, key and what would be valid.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "peral/host/host.hpp"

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

}  // namespace

TEST(Config, ValidConfigPasses) { EXPECT_EQ(error_of(std::string(kHead) + "  - {name: a, type: talker}\n"), ""); }

TEST(Config, UnknownComponentTypeListsAvailable) {
  auto e = error_of(std::string(kHead) + "  - {name: a, type: talkr}\n");
  EXPECT_NE(e.find("c.yaml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown component type 'talkr'"), std::string::npos) << e;
  EXPECT_NE(e.find("talker"), std::string::npos) << e;
  EXPECT_NE(e.find("listener"), std::string::npos) << e;
}

TEST(Config, UnknownParamSuggestsClosest) {
  auto e = error_of(std::string(kHead) + "  - name: a\n    type: talker\n    params:\n      rte: 5\n");
  EXPECT_NE(e.find("c.yaml:6"), std::string::npos) << e;
  EXPECT_NE(e.find("params.rte"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'rate'"), std::string::npos) << e;
}

TEST(Config, WrongTypeNamesExpectedType) {
  auto e = error_of(std::string(kHead) + "  - name: a\n    type: talker\n    params:\n      rate: fast\n");
  EXPECT_NE(e.find("c.yaml:6"), std::string::npos) << e;
  EXPECT_NE(e.find("expected double"), std::string::npos) << e;
  EXPECT_NE(e.find("fast"), std::string::npos) << e;
}

TEST(Config, ComponentValidationErrorNamesKey) {
  auto e = error_of(std::string(kHead) + "  - name: a\n    type: talker\n    params: {rate: -1}\n");
  EXPECT_NE(e.find("params.rate"), std::string::npos) << e;
  EXPECT_NE(e.find("must be > 0"), std::string::npos) << e;
}

TEST(Config, MissingRequiredParam) {
  // Dry run does not enforce required values (describe/check of partial configs), a real configure does.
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
  auto e = error_of(std::string(kHead) + "  - {name: r, type: test_required, params: {path: x, mode: wild}}\n");
  EXPECT_NE(e.find("'wild' is not valid; valid: off, fixed, adaptive"), std::string::npos) << e;
}

TEST(Config, DuplicateNames) {
  auto e = error_of(std::string(kHead) + "  - {name: a, type: talker}\n  - {name: a, type: listener}\n");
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
  auto dir = std::filesystem::temp_directory_path() / ("peral_plugins_" + std::to_string(::getpid()));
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
