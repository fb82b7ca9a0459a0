// Every ctest must keep DDS on this machine: the tests made by peral_test() get
// PERAL_LOCALHOST_ONLY=1 from the helper, the add_test() ones from peral_pin_tests_to_loopback().
// This reads the registered tests back from ctest itself, so a new script test that forgets the
// pinning fails here instead of sending multicast discovery onto the network.
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace {

std::string run(const std::string& cmd) {
  std::string out;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return out;
  char buf[65536];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  ::pclose(p);
  return out;
}

}  // namespace

TEST(Loopback, EveryTestPinsDdsToLoopback) {
  const std::string json = run(std::string("'") + PERAL_CTEST + "' --test-dir '" + PERAL_BUILD_DIR +
                               "' --show-only=json-v1 2>/dev/null");
  const auto doc = nlohmann::json::parse(json, nullptr, false);
  ASSERT_FALSE(doc.is_discarded()) << "ctest --show-only=json-v1 printed no JSON";
  ASSERT_TRUE(doc.contains("tests"));
  std::vector<std::string> unpinned;
  int checked = 0;
  for (const auto& t : doc["tests"]) {
    const std::string name = t.value("name", "");
    if (name.size() > 10 && name.ends_with("_NOT_BUILT"))
      continue;  // placeholder of an unbuilt binary
    ++checked;
    bool pinned = false;
    for (const auto& p : t.value("properties", nlohmann::json::array()))
      if (p.value("name", "") == "ENVIRONMENT")
        for (const auto& v : p["value"]) pinned = pinned || v == "PERAL_LOCALHOST_ONLY=1";
    if (!pinned) unpinned.push_back(name);
  }
  EXPECT_GT(checked, 50) << "fewer registered tests than expected: is this the right build dir?";
  std::string list;
  for (const auto& n : unpinned) list += "\n  " + n;
  EXPECT_TRUE(unpinned.empty()) << unpinned.size()
                                << " tests without PERAL_LOCALHOST_ONLY=1 (use peral_test() or "
                                << "call peral_pin_tests_to_loopback() after add_test()):" << list;
}
