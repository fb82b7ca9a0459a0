// Recording for real: a lockstep simulated run records the sensor topics in-process; `peral play`
// feeds them into odometry + mapping and must produce the same map, byte for byte. The file is
// checked by an independent reader (@mcap/core under node, skipped without it). `peral record`
// over DDS closes cleanly on SIGINT and leaves a readable file when killed; `peral play --info`
// summarises both.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "peral/recording/mcap_reader.hpp"
#include "process.hpp"

namespace fs = std::filesystem;
using peral::recording::McapMessage;
using peral::recording::McapReader;
using peral::recording::McapReadStatus;
using peral::testing::slurp;
using peral::testing::spawn;
using peral::testing::wait_exit;

namespace {

const fs::path kDir = fs::temp_directory_path() / ("peral_record_" + std::to_string(::getpid()));
const std::string kPeral = std::string(PERAL_BIN_DIR) + "/peral";
const fs::path kNodeCheck = fs::path(PERAL_SOURCE_DIR) / "tests/recording/mcap_check";

bool plugins_built() {
  for (auto* p : {"sim", "lidar_ingest", "odometry", "mapping", "planner", "controller", "recorder",
                  "player"})
    if (!fs::exists(fs::path(PERAL_PLUGIN_DIR) / (std::string("libperal_component_") + p + ".so")))
      return false;
  return true;
}

std::string stack(const std::string& map_out) {
  return "  - {name: ingest, type: lidar_ingest}\n"
         "  - {name: odometry, type: odometry, params: {initial_pose: [-2.5, -1.6, 0.3, 0, 0, "
         "0]}}\n"
         "  - {name: mapping, type: mapping, params: {output: " +
         map_out + "}}\n";
}

int run(const std::vector<std::string>& args, const std::string& log) {
  return wait_exit(spawn(args, kDir / log));
}

struct ReadBack {
  std::uint64_t messages{0};
  std::map<std::string, std::uint64_t> per_topic;
  McapReadStatus status;
};
ReadBack read_back(const fs::path& p) {
  ReadBack r;
  McapReader reader;
  std::string err;
  if (!reader.open(p.string(), &err)) {
    r.status.error = err;
    return r;
  }
  McapMessage m;
  while (reader.next(m)) {
    ++r.messages;
    ++r.per_topic[reader.channels().at(m.channel_id).topic];
  }
  r.status = reader.status();
  return r;
}

// The independent reader's JSON line, or "" when node or its packages are missing.
std::string node_check(const fs::path& file, bool stream, std::string* why) {
  if (!fs::exists("/usr/bin/node") && std::system("command -v node >/dev/null 2>&1") != 0)
    return *why = "node not installed", "";
  if (!fs::exists(kNodeCheck / "node_modules/@mcap/core"))
    return *why = "@mcap/core not installed (./dev deps runs npm ci)", "";
  auto out = kDir / "node.json";
  std::string cmd = "cd '" + kNodeCheck.string() + "' && node check.mjs '" + file.string() + "'" +
                    (stream ? " --stream" : "") + " > '" + out.string() + "' 2>&1";
  int rc = std::system(cmd.c_str());
  std::string s = slurp(out);
  if (rc != 0) *why = "node check failed: " + s;
  return s;
}

}  // namespace

class Recording : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!plugins_built()) GTEST_SKIP() << "stack, recorder or player plugin not built";
    ::setenv("PERAL_LOCALHOST_ONLY", "1", 1);
    fs::create_directories(kDir);
  }
  static void TearDownTestSuite() { fs::remove_all(kDir); }
};

TEST_F(Recording, PlayIntoOdometryAndMappingGivesTheSameMap) {
  std::ofstream(kDir / "original.yaml")
      << "host: {name: original, clock: sim, dds: false}\n"
         "components:\n"
         "  - {name: sim, type: sim, params: {world: lab, platform: sphere}}\n"
      << stack((kDir / "a").string())
      << "  - {name: planner, type: planner, params: {mode: trajectory, shape: figure8, speed: "
         "0.5, origin_from_odom: true}}\n"
         "  - {name: controller, type: controller, params: {mode: trajectory, excitation: fixed}}\n"
         "  - {name: rec, type: recorder, params: {out: "
      << (kDir / "run.mcap").string()
      << ", topics: [lidar/raw, imu, odom, drive/wheels, map/stats, controller/excitation]}}\n";
  std::ofstream(kDir / "replay.yaml")
      << "host: {name: replay, clock: sim, dds: false}\ncomponents:\n"
      << stack((kDir / "b").string());
  ASSERT_EQ(run({kPeral, "run", (kDir / "original.yaml").string(), "--for", "8"}, "original.log"),
            0)
      << slurp(kDir / "original.log");
  auto rb = read_back(kDir / "run.mcap");
  ASSERT_TRUE(rb.status.footer_ok) << rb.status.error;
  EXPECT_EQ(rb.status.summary_messages, rb.messages);
  EXPECT_NEAR(static_cast<double>(rb.per_topic["/lidar/raw"]), 80, 2) << "10 Hz for 8 s";
  EXPECT_NEAR(static_cast<double>(rb.per_topic["/imu"]), 1600, 10) << "200 Hz for 8 s";

  ASSERT_EQ(run({kPeral, "play", (kDir / "run.mcap").string(), "--config",
                 (kDir / "replay.yaml").string(), "--topics", "lidar/raw", "imu"},
                "replay.log"),
            0)
      << slurp(kDir / "replay.log");
  auto a = slurp(kDir / "a.bt"), b = slurp(kDir / "b.bt");
  ASSERT_GT(a.size(), 1000u) << slurp(kDir / "original.log");
  EXPECT_EQ(a.size(), b.size()) << slurp(kDir / "replay.log");
  EXPECT_TRUE(a == b) << "replayed map differs from the recorded run's";

  // Independent reader: Foxglove's @mcap/core, indexed (summary, chunk indexes, CRCs).
  std::string why;
  auto js = node_check(kDir / "run.mcap", false, &why);
  if (js.empty() && why.find("failed") == std::string::npos)
    GTEST_SKIP() << "independent reader skipped: " << why;
  ASSERT_TRUE(why.empty()) << why;
  EXPECT_NE(js.find("\"messages\":" + std::to_string(rb.messages) + ","), std::string::npos) << js;
  EXPECT_NE(js.find("\"sensor_msgs/msg/PointCloud2\":\"ros2msg\""), std::string::npos) << js;
  EXPECT_NE(js.find("\"profile\":\"ros2\""), std::string::npos) << js;
}

TEST_F(Recording, RecordOverDdsClosesOnSigintAndSurvivesAKill) {
  const int domain = 60 + ::getpid() % 150;
  std::ofstream(kDir / "robot.yaml")
      << "host: {name: robot, domain_id: " << domain
      << ", clock: sim, pace: 1.0}\n"
         "components:\n  - {name: sim, type: sim, params: {world: lab, platform: sphere}}\n";
  pid_t robot =
      spawn({kPeral, "run", (kDir / "robot.yaml").string(), "--for", "40"}, kDir / "robot.log");
  auto record = [&](const std::string& name, int sig) {
    pid_t r = spawn({kPeral, "record", "imu", "sim/ground_truth", "--out", (kDir / name).string(),
                     "--domain", std::to_string(domain), "--chunk-size", "16384"},
                    kDir / (name + ".log"));
    // Wait until a few chunks reached the disk, then stop it.
    auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < end &&
           (!fs::exists(kDir / name) || fs::file_size(kDir / name) < 200000))
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    ::kill(r, sig);
    return wait_exit(r);
  };
  EXPECT_EQ(record("clean.mcap", SIGINT), 0) << slurp(kDir / "clean.mcap.log");
  EXPECT_EQ(record("killed.mcap", SIGKILL), 128 + SIGKILL);
  ::kill(robot, SIGINT);
  wait_exit(robot);

  auto clean = read_back(kDir / "clean.mcap");
  EXPECT_TRUE(clean.status.footer_ok) << clean.status.error << "\n"
                                      << slurp(kDir / "clean.mcap.log");
  EXPECT_GT(clean.per_topic["/imu"], 100u);
  EXPECT_GT(clean.per_topic["/sim/ground_truth"], 50u);
  auto killed = read_back(kDir / "killed.mcap");
  EXPECT_FALSE(killed.status.footer_ok);
  EXPECT_EQ(killed.status.state, McapReadStatus::State::Truncated) << killed.status.error;
  EXPECT_GT(killed.per_topic["/imu"], 100u) << "chunks flushed before the kill are readable";
  // `peral play --info` summarises both: the reader's message counts, the killed one truncated.
  EXPECT_EQ(run({kPeral, "play", (kDir / "clean.mcap").string(), "--info"}, "info.log"), 0);
  auto info = slurp(kDir / "info.log");
  EXPECT_NE(info.find(" " + std::to_string(clean.messages) + " messages over "), std::string::npos)
      << info;
  EXPECT_NE(info.find("; complete"), std::string::npos) << info;
  EXPECT_NE(info.find("/imu"), std::string::npos) << info;
  EXPECT_NE(info.find("sensor_msgs/msg/Imu"), std::string::npos) << info;
  EXPECT_EQ(run({kPeral, "play", (kDir / "killed.mcap").string(), "--info"}, "info.log"), 0);
  info = slurp(kDir / "info.log");
  EXPECT_NE(info.find(" " + std::to_string(killed.messages) + " messages over "), std::string::npos)
      << info;
  EXPECT_NE(info.find("; truncated"), std::string::npos) << info;

  std::string why;
  auto js = node_check(kDir / "killed.mcap", true, &why);
  if (js.empty() && why.find("failed") == std::string::npos)
    GTEST_SKIP() << "independent reader skipped: " << why;
  EXPECT_NE(js.find("\"messages\":" + std::to_string(killed.messages) + ","), std::string::npos)
      << js << why;
  js = node_check(kDir / "clean.mcap", false, &why);
  EXPECT_NE(js.find("\"messages\":" + std::to_string(clean.messages) + ","), std::string::npos)
      << js << why;
}
