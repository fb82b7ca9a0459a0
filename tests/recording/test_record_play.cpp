// Recording for real: a lockstep simulated run records the sensor topics in-process; `peral play`
// feeds them into odometry + mapping and must produce the same map, byte for byte. The file is
// checked by an independent reader (@mcap/core under node, skipped without it). `peral record`
// over DDS closes cleanly on SIGINT and leaves a readable file when killed; `peral play --info`
// summarises both.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "peral/recording/mcap_reader.hpp"
#include "peral/recording/mcap_writer.hpp"
#include "peral/util/pcd.hpp"
#include "process.hpp"

namespace fs = std::filesystem;
using peral::recording::McapMessage;
using peral::recording::McapReader;
using peral::recording::McapReadStatus;
using peral::recording::McapWriter;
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

// The payloads of one channel, in file order.
std::vector<std::vector<std::uint8_t>> payloads(const fs::path& p, const std::string& topic) {
  std::vector<std::vector<std::uint8_t>> out;
  McapReader reader;
  std::string err;
  if (!reader.open(p.string(), &err)) return out;
  McapMessage m;
  while (reader.next(m))
    if (reader.channels().at(m.channel_id).topic == topic) out.push_back(std::move(m.data));
  return out;
}

// N of the last "map saved ... (N frames)" line of a log, -1 when there is none.
int frames_mapped(const std::string& log) {
  const auto at = log.rfind("map saved to ");
  if (at == std::string::npos) return -1;
  const auto open = log.find('(', at);
  return open == std::string::npos ? -1 : std::atoi(log.c_str() + open + 1);
}

// Occupied voxels of a mapping .pcd (voxel centres, keyed to the millimetre).
std::set<std::array<long, 3>> voxels(const fs::path& pcd) {
  std::set<std::array<long, 3>> out;
  for (const auto& p : peral::util::read_pcd(pcd.string()).points)
    out.insert({std::lround(p.x() * 1e3), std::lround(p.y() * 1e3), std::lround(p.z() * 1e3)});
  return out;
}

// |A and B| / |A or B|.
double jaccard(const std::set<std::array<long, 3>>& a, const std::set<std::array<long, 3>>& b) {
  std::size_t both = 0;
  for (const auto& k : a) both += b.count(k);
  const std::size_t either = a.size() + b.size() - both;
  return either ? double(both) / double(either) : 1.0;
}

// Copy the messages of `in` from `from_s` seconds after its first log_time on into `out`, as a
// recorder started that late would have written them.
void copy_from(const fs::path& in, const fs::path& out, double from_s) {
  McapReader r;
  McapWriter w;
  std::string err;
  ASSERT_TRUE(r.open(in.string(), &err)) << err;
  ASSERT_TRUE(w.open(out.string(), {}, &err)) << err;
  std::map<std::uint16_t, std::uint16_t> schema, channel;
  McapMessage m;
  std::uint64_t first = 0;
  while (r.next(m)) {
    if (first == 0) first = m.log_time;
    if (double(m.log_time - first) < from_s * 1e9) continue;
    if (!channel.count(m.channel_id)) {
      const auto& ch = r.channels().at(m.channel_id);
      if (!schema.count(ch.schema_id)) {
        const auto& sc = r.schemas().at(ch.schema_id);
        schema[ch.schema_id] = w.add_schema(sc.name, sc.encoding, sc.data);
      }
      channel[m.channel_id] =
          w.add_channel(schema[ch.schema_id], ch.topic, ch.message_encoding, ch.metadata);
    }
    w.write(channel[m.channel_id], m.sequence, m.log_time, m.publish_time, m.data.data(),
            m.data.size());
  }
  ASSERT_TRUE(w.close()) << w.error();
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
      << stack((kDir / "b").string())
      << "  - {name: rec, type: recorder, params: {out: " << (kDir / "replay.mcap").string()
      << ", topics: [odom]}}\n";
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
  // The odometry reruns to the same estimates: every odom message equal, byte for byte.
  const auto odom_a = payloads(kDir / "run.mcap", "/odom"),
             odom_b = payloads(kDir / "replay.mcap", "/odom");
  EXPECT_GT(odom_a.size(), 60u) << "about 10 Hz for 8 s";
  EXPECT_EQ(odom_a.size(), odom_b.size());
  EXPECT_TRUE(odom_a == odom_b) << "replayed odometry differs from the recorded run's";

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

// A robot on the system clock (log_time and header stamps since 1970), recorded over DDS by
// `peral record` from before it moves, replays into a lockstep odometry + mapping: the player
// starts the recording at the sim clock's start, and the map is the robot's own. A recording
// that starts while the robot moves cannot initialise the odometry (it needs 0.5 s of IMU at
// rest at initial_pose): the replay maps nothing, and the player says why at the end.
TEST_F(Recording, WallClockRecordingReplaysIntoLockstepOdometryAndMapping) {
  const int domain = 60 + (::getpid() + 75) % 150;
  std::ofstream(kDir / "wall_robot.yaml")
      << "host: {name: robot, domain_id: " << domain
      << ", clock: system}\n"
         "components:\n"
         "  - {name: sim, type: sim, params: {world: lab, platform: sphere}}\n"
      << stack((kDir / "wall_a").string())
      // start_delay: the robot stays at rest for 4 s, so the recorder has matched it well before
      // it moves, even on a loaded machine.
      << "  - {name: planner, type: planner, params: {mode: trajectory, shape: figure8, speed: "
         "0.5, origin_from_odom: true, start_delay: 4}}\n"
         "  - {name: controller, type: controller, params: {mode: trajectory, excitation: "
         "fixed}}\n";
  std::ofstream(kDir / "wall_replay.yaml")
      << "host: {name: replay, clock: sim, dds: false}\ncomponents:\n"
      << stack((kDir / "wall_b").string());
  const fs::path file = kDir / "wall.mcap";
  pid_t rec = spawn({kPeral, "record", "lidar/raw", "imu", "--out", file.string(), "--domain",
                     std::to_string(domain)},
                    kDir / "wall_record.log");
  // The recorder has its readers once its file exists (the recorder component opened it).
  for (auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
       !fs::exists(file) && std::chrono::steady_clock::now() < end;)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_TRUE(fs::exists(file)) << slurp(kDir / "wall_record.log");
  EXPECT_EQ(
      run({kPeral, "run", (kDir / "wall_robot.yaml").string(), "--for", "14"}, "wall_robot.log"), 0)
      << slurp(kDir / "wall_robot.log");
  ::kill(rec, SIGINT);
  ASSERT_EQ(wait_exit(rec), 0) << slurp(kDir / "wall_record.log");
  auto rb = read_back(file);
  ASSERT_TRUE(rb.status.footer_ok) << rb.status.error;
  EXPECT_GT(rb.per_topic["/lidar/raw"], 100u) << "10 Hz for 14 s";

  ASSERT_EQ(run({kPeral, "play", file.string(), "--config", (kDir / "wall_replay.yaml").string(),
                 "--topics", "lidar/raw", "imu"},
                "wall_replay.log"),
            0)
      << slurp(kDir / "wall_replay.log");
  const std::string robot_log = slurp(kDir / "wall_robot.log"),
                    replay_log = slurp(kDir / "wall_replay.log");
  const int robot_frames = frames_mapped(robot_log), replay_frames = frames_mapped(replay_log);
  ASSERT_GT(robot_frames, 100) << robot_log;
  // Tolerance: the recorder may match the robot's writers a few frames after the robot's own
  // mapping starts (discovery), and a best-effort frame may be lost in transit; each missing
  // frame changes a few voxels of the map.
  EXPECT_GE(replay_frames, robot_frames - 5) << replay_log;
  EXPECT_LE(replay_frames, robot_frames) << replay_log;
  const auto a = voxels(kDir / "wall_a.pcd"), b = voxels(kDir / "wall_b.pcd");
  ASSERT_GT(a.size(), 10000u);
  const double same = jaccard(a, b);
  std::printf("robot %d frames, %zu voxels; replay %d frames, %zu voxels; shared %.4f\n",
              robot_frames, a.size(), replay_frames, b.size(), same);
  // A missing frame shifts the phase of the mapper's rotating carving-ray subset for every later
  // frame (components/mapping/README.md, Map update), so the free space carved differs: one frame
  // missed gave 0.933 (fresh-clone CI, session 6); all frames there give >= 0.95.
  const double need = replay_frames == robot_frames ? 0.95 : 0.90;
  EXPECT_GE(same, need) << "occupied voxels shared by the robot's and the replayed map ("
                        << robot_frames - replay_frames << " frames missing)";

  // The same recording from 9 s on: the robot is moving (it started at ~4.5 s).
  copy_from(file, kDir / "late.mcap", 9.0);
  ASSERT_EQ(run({kPeral, "play", (kDir / "late.mcap").string(), "--config",
                 (kDir / "wall_replay.yaml").string(), "--topics", "lidar/raw", "imu"},
                "late_replay.log"),
            0);
  const std::string late_log = slurp(kDir / "late_replay.log");
  EXPECT_EQ(frames_mapped(late_log), 0) << late_log;
  EXPECT_NE(late_log.find("at the end of the recording odometry reports WARN: waiting for a "
                          "stationary IMU interval"),
            std::string::npos)
      << late_log;
}

// A file's topic names and stamps come from outside: 1 ns apart the rate is 1e9 Hz and a topic
// name can be longer than any fixed column. `--info` keeps every row aligned with its header.
TEST_F(Recording, InfoKeepsColumnsAlignedForExtremeRatesAndLongNames) {
  const fs::path f = kDir / "extreme.mcap";
  McapWriter w;
  std::string err;
  ASSERT_TRUE(w.open(f.string(), {}, &err)) << err;
  const auto s = w.add_schema("std_msgs/msg/String", "ros2msg", "string data");
  const std::string long_topic = "/" + std::string(60, 'x');
  const auto a = w.add_channel(s, long_topic, "cdr"), b = w.add_channel(s, "/slow", "cdr");
  const std::uint8_t payload[8] = {0, 1, 0, 0, 0, 0, 0, 0};
  for (std::uint32_t i = 0; i < 1000; ++i) w.write(a, i, 1'000'000'000ULL + i, 0, payload, 8);
  w.write(b, 0, 1'000'000'000ULL, 0, payload, 8);
  w.write(b, 1, 3'000'000'000ULL, 0, payload, 8);
  ASSERT_TRUE(w.close());
  ASSERT_EQ(run({kPeral, "play", f.string(), "--info"}, "extreme.log"), 0);
  std::istringstream in(slurp(kDir / "extreme.log"));
  std::string line, header;
  std::getline(in, line);  // the file summary
  EXPECT_NE(line.find("1002 messages over 2.00 s"), std::string::npos) << line;
  std::getline(in, header);
  EXPECT_EQ(header.find("topic"), 0u) << header;
  int rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    EXPECT_EQ(line.size(), header.size()) << "\n" << header << "\n" << line;
    if (line.find(long_topic) == 0) {
      EXPECT_NE(line.find("1.00e+09"), std::string::npos) << line;  // 999 gaps of 1 ns
    } else {
      EXPECT_EQ(line.find("/slow"), 0u) << line;
      EXPECT_NE(line.find(" 0.50"), std::string::npos) << line;
    }
  }
  EXPECT_EQ(rows, 2);
}
