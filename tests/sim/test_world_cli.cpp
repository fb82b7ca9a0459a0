// `peral world ...` end to end: info, preview, reference (PCD + .bt), and a clear error for a
// broken world file (exit code 2, file:line on stderr).
#include <unistd.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace {
const fs::path kPeral = fs::path(PERAL_BIN_DIR) / "peral";
const fs::path kTmp =
    fs::temp_directory_path() / ("peral_sim_cli_test_" + std::to_string(::getpid()));

int run(const std::string& args, std::string* err = nullptr) {
  fs::create_directories(kTmp);
  const fs::path e = kTmp / "stderr.txt";
  const int rc = std::system(
      (kPeral.string() + " " + args + " > " + (kTmp / "stdout.txt").string() + " 2> " + e.string())
          .c_str());
  if (err) {
    std::ifstream in(e);
    std::stringstream ss;
    ss << in.rdbuf();
    *err = ss.str();
  }
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}
}  // namespace

TEST(WorldCli, InfoPreviewReference) {
  if (!fs::exists(kPeral)) GTEST_SKIP() << "peral CLI not built: " << kPeral;
  EXPECT_EQ(run("world info tactical"), 0);
  const fs::path png = kTmp / "tactical.png";
  EXPECT_EQ(run("world preview tactical --out " + png.string() + " --pixel 0.05"), 0);
  EXPECT_GT(fs::file_size(png), 1000u);
  const fs::path ref = kTmp / "lab_ref.pcd";
  EXPECT_EQ(run("world reference lab --out " + ref.string() + " --resolution 0.2 --step 1.0"), 0);
  EXPECT_TRUE(fs::exists(kTmp / "lab_ref.pcd"));
  EXPECT_TRUE(fs::exists(kTmp / "lab_ref.bt"));
}

TEST(WorldCli, BrokenWorldIsExitCode2WithFileAndLine) {
  if (!fs::exists(kPeral)) GTEST_SKIP() << "peral CLI not built: " << kPeral;
  fs::create_directories(kTmp);
  const fs::path bad = kTmp / "broken.yaml";
  std::ofstream(bad)
      << "name: x\nfloor: {x: [0, 1], y: [0, 1]}\nobjects:\n  - mesh: {file: missing.obj}\n";
  std::string err;
  EXPECT_EQ(run("world preview " + bad.string() + " --out " + (kTmp / "x.png").string(), &err), 2);
  EXPECT_NE(err.find("broken.yaml:4"), std::string::npos) << err;
  EXPECT_NE(err.find("missing.obj"), std::string::npos) << err;
  EXPECT_EQ(run("world info no_such_world", &err), 2);
  EXPECT_NE(err.find("no_such_world"), std::string::npos) << err;
}
