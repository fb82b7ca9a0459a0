// deploy/: the Slurm array scripts and the Kubernetes Indexed Job cannot run here (no scheduler,
// no container engine), so they are checked statically: valid shell and YAML, the shard count
// consistent within each file, and the image, executable, experiment file and CLI options they
// name exist in this repository and this build.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <regex>

#include "process.hpp"

namespace fs = std::filesystem;
using peral::testing::slurp;

namespace {

const fs::path kRoot(PERAL_SOURCE_DIR);

int sh(const std::string& cmd) {
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

// In-image path -> repository path: the image installs the .deb, whose config/ tree is
// /usr/share/peral/config (cmake/PeralInstall.cmake).
fs::path repo_path(const std::string& image_path) {
  const std::string prefix = "/usr/share/peral/";
  EXPECT_EQ(image_path.rfind(prefix, 0), 0u) << image_path;
  return kRoot / image_path.substr(prefix.size());
}

}  // namespace

TEST(ExperimentDeploy, DockerfileHasTheExperimentImage) {
  const auto df = slurp(kRoot / "docker/Dockerfile");
  EXPECT_NE(df.find("FROM runtime AS experiment"), std::string::npos);
  EXPECT_NE(df.find("ENTRYPOINT [\"/usr/bin/peral\", \"experiment\"]"), std::string::npos);
  // The runtime stage installs the .deb: peral in /usr/bin, config/ in /usr/share/peral/config.
  const auto inst = slurp(kRoot / "cmake/PeralInstall.cmake");
  EXPECT_NE(inst.find("install(TARGETS peral RUNTIME DESTINATION bin)"), std::string::npos);
  EXPECT_NE(inst.find("DESTINATION share/peral/config"), std::string::npos);
  EXPECT_NE(inst.find("set(CPACK_PACKAGING_INSTALL_PREFIX /usr)"), std::string::npos);
}

TEST(ExperimentDeploy, KubernetesIndexedJobIsValidAndConsistent) {
  const std::string df = slurp(kRoot / "docker/Dockerfile");
  std::size_t jobs = 0;
  for (const auto& e : fs::directory_iterator(kRoot / "deploy/k8s")) {
    if (e.path().extension() != ".yaml") continue;
    std::vector<YAML::Node> docs;
    ASSERT_NO_THROW(docs = YAML::LoadAllFromFile(e.path().string())) << e.path();
    for (const auto& d : docs) {
      ASSERT_TRUE(d["apiVersion"] && d["kind"]) << e.path();
      if (d["kind"].as<std::string>() != "Job") continue;
      ++jobs;
      const auto spec = d["spec"];
      const auto c = spec["template"]["spec"]["containers"][0];
      ASSERT_TRUE(c.IsMap()) << e.path();
      // Image: peral-<target>:tag, a stage of docker/Dockerfile.
      const auto image = c["image"].as<std::string>();
      std::smatch m;
      ASSERT_TRUE(std::regex_match(image, m, std::regex("peral-([a-z]+):[A-Za-z0-9._-]+")))
          << image;
      EXPECT_NE(df.find("AS " + m[1].str()), std::string::npos)
          << "no Dockerfile stage for " << image;
      std::string cmdline;
      for (const auto& a : c["command"]) cmdline += a.as<std::string>() + " ";
      for (const auto& a : c["args"]) cmdline += a.as<std::string>() + " ";
      EXPECT_NE(cmdline.find("/usr/bin/peral experiment"), std::string::npos) << cmdline;
      // Every in-image config file it names exists in the repository.
      const std::regex config_path("/usr/share/peral/config/[A-Za-z0-9_./-]+");
      for (std::sregex_iterator it(cmdline.begin(), cmdline.end(), config_path), end; it != end;
           ++it)
        EXPECT_TRUE(fs::exists(repo_path(it->str()))) << it->str();
      if (spec["completionMode"] && spec["completionMode"].as<std::string>() == "Indexed") {
        const int n = spec["completions"].as<int>();
        EXPECT_NE(cmdline.find("--shard $(SHARD)/" + std::to_string(n) + " "), std::string::npos)
            << cmdline;
        EXPECT_EQ(c["env"][0]["valueFrom"]["fieldRef"]["fieldPath"].as<std::string>(),
                  "metadata.annotations['batch.kubernetes.io/job-completion-index']");
        EXPECT_LE(spec["parallelism"].as<int>(), n);
      } else {
        EXPECT_NE(cmdline.find("experiment merge"), std::string::npos) << cmdline;
      }
    }
  }
  EXPECT_EQ(jobs, 2u);  // the indexed shards and the merge
}

TEST(ExperimentDeploy, SlurmScriptsAreValidShellAndNameWhatExists) {
  const fs::path dir = kRoot / "deploy/slurm";
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    const auto ext = e.path().extension();
    if (ext != ".sbatch" && ext != ".sh") continue;
    ++n;
    EXPECT_EQ(sh("bash -n '" + e.path().string() + "'"), 0)
        << e.path() << " has a shell syntax error";
    EXPECT_TRUE((fs::status(e.path()).permissions() & fs::perms::owner_exec) != fs::perms::none)
        << e.path();
  }
  EXPECT_EQ(n, 3u);
  const auto array = slurp(dir / "experiment_array.sbatch");
  EXPECT_TRUE(std::regex_search(array, std::regex("#SBATCH --array=0-[0-9]+")));
  EXPECT_NE(array.find("--shard \"$SHARD/$SHARDS\""), std::string::npos);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(array, m, std::regex("EXPERIMENT=\\$\\{EXPERIMENT:-([^}]+)\\}")));
  EXPECT_TRUE(fs::exists(kRoot / m[1].str())) << m[1].str();
  ASSERT_TRUE(std::regex_search(array, m, std::regex("PERAL=\\$\\{PERAL:-([^}]+)\\}")));
  EXPECT_EQ(m[1].str(), "build/bin/peral");  // what ./dev build produces
  EXPECT_NE(slurp(dir / "merge.sbatch").find("experiment merge"), std::string::npos);
}

TEST(ExperimentDeploy, TheCommandsTheyRunExist) {
  const std::string peral = std::string(PERAL_BIN_DIR) + "/peral";
  if (!fs::exists(peral)) GTEST_SKIP() << "peral not built: " << peral;
  const fs::path out =
      fs::temp_directory_path() / ("peral_deploy_help_" + std::to_string(::getpid()));
  EXPECT_EQ(sh(peral + " experiment --help > " + out.string() + " 2>&1"), 0);
  EXPECT_NE(slurp(out).find("--shard"), std::string::npos) << slurp(out);
  EXPECT_EQ(sh(peral + " experiment merge --help > " + out.string() + " 2>&1"), 0) << slurp(out);
  // The shard the Indexed Job's pod 3 of 8 would run: a non-empty slice of paper.yaml.
  EXPECT_EQ(sh(peral + " experiment " + (kRoot / "config/experiments/paper.yaml").string() +
               " --list --shard 3/8 > " + out.string() + " 2>&1"),
            0)
      << slurp(out);
  EXPECT_NE(slurp(out).find("(60 s)"), std::string::npos) << slurp(out);
  fs::remove(out);
}
