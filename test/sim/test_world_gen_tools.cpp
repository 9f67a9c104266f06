// The world_gen tool (arguments, exit status, its files) and scripts/world_bench's argument
// handling (--dry-run) and table (--tabulate on reports written here). No ROS, no missions.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct Result {
  int code = -1;
  std::string output;
};

Result run(const std::string& command) {
  Result r;
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[512];
  while (fgets(buf, sizeof buf, p)) r.output += buf;
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}
Result worldGen(const std::string& args) { return run(std::string(ME_WORLD_GEN) + " " + args); }
Result bench(const std::string& args) {
  return run(std::string(ME_SOURCE_DIR) + "/scripts/world_bench " + args);
}
bool has(const Result& r, const std::string& s) { return r.output.find(s) != std::string::npos; }
std::string readFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class Tools : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() /
        ("me_world_gen_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(Tools, WorldGenWritesTheWorldAndItsInfo) {
  const std::string w = (dir_ / "w.yaml").string(), info = (dir_ / "i.yaml").string();
  Result r = worldGen("--seed 1000 --family pit --out " + w + " --info " + info);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(has(r, "family: pit")) << r.output;
  EXPECT_NE(readFile(w).find("pits:"), std::string::npos);
  EXPECT_NE(readFile(info).find("has_barrier: true"), std::string::npos);
  const std::string first = readFile(w);
  ASSERT_EQ(worldGen("--seed 1000 --family pit --out " + w).code, 0);
  EXPECT_EQ(readFile(w), first);  // byte for byte
  r = worldGen("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_TRUE(has(r, "--family"));
  // The ground truth of an existing world.
  r = worldGen("--analyze " + std::string(ME_SOURCE_DIR) + "/config/worlds/stairs_short.yaml");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(has(r, "name: stairs_short")) << r.output;
  EXPECT_TRUE(has(r, "has_barrier: true")) << r.output;
  EXPECT_EQ(worldGen("--analyze " + w + " --seed 3").code, 2);
  EXPECT_EQ(worldGen("--analyze /nonexistent.yaml").code, 1);
}

TEST_F(Tools, WorldGenRefusesBadArguments) {
  const std::string w = (dir_ / "w.yaml").string();
  Result r = worldGen("--out " + w);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r, "--seed is required")) << r.output;
  r = worldGen("--seed 3 --out " + w + " --family cliff");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r, "'cliff' is not one of")) << r.output;
  r = worldGen("--seed -4 --out " + w);
  EXPECT_EQ(r.code, 2) << r.output;
  r = worldGen("--seed abc --out " + w);
  EXPECT_EQ(r.code, 2) << r.output;
  r = worldGen("--seed 3");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r, "--out is required")) << r.output;
  r = worldGen("--seed 3 --out /nonexistent_dir/w.yaml");
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(has(r, "cannot write")) << r.output;
  EXPECT_FALSE(fs::exists(w));
}

TEST_F(Tools, WorldBenchDryRunShowsEachSeedsCommands) {
  const std::string out = (dir_ / "bench").string();
  Result r =
      bench("--seeds 1000-1002 --lanes 2 --family drop --duration 30 --dry-run --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  for (const std::string seed : {"1000", "1001", "1002"}) {
    EXPECT_TRUE(has(r, "world_gen --seed " + seed + " --family drop --out " + out +
                           "/worlds/seed_" + seed + ".yaml"))
        << r.output;
    EXPECT_TRUE(has(r, "scripts/demo --world " + out + "/worlds/seed_" + seed + ".yaml --seed " +
                           seed + " --no-build --duration 30"))
        << r.output;
  }
  EXPECT_TRUE(has(r, "11711")) << r.output;  // lane 0's ports
  EXPECT_TRUE(has(r, "11731")) << r.output;  // lane 1's
  EXPECT_FALSE(fs::exists(out));             // a dry run writes nothing
  r = bench("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_TRUE(has(r, "--seeds A-B"));
}

TEST_F(Tools, WorldBenchRefusesBadArguments) {
  struct Case {
    std::string args, message;
  };
  for (const Case& c :
       {Case{"", "--seeds A-B is required"}, Case{"--seeds 12x", "--seeds must be A-B or A"},
        Case{"--seeds 9-3", "A must not exceed B"},
        Case{"--seeds 1-2 --lanes 0", "--lanes must be a positive integer"},
        Case{"--seeds 1-2 --family cliff", "--family must be one of"},
        Case{"--seeds 1-2 --duration", "--duration needs a value"},
        Case{"--seeds 1-2 --duration abc", "--duration must be a positive"},
        Case{"--seeds 1-2 --bogus", "unknown option '--bogus'"}}) {
    const Result r = bench(c.args + " --dry-run");
    EXPECT_EQ(r.code, 2) << c.args << ": " << r.output;
    EXPECT_TRUE(has(r, c.message)) << c.args << ": " << r.output;
  }
}

// Two seeds: one with a report (a barrier world, deployed 0.4 m from it), one whose mission
// failed; the table has both, the failed one marked, and the exit status says a run failed.
TEST_F(Tools, WorldBenchTabulatesAndMarksFailedRuns) {
  const fs::path out = dir_ / "bench";
  fs::create_directories(out / "worlds");
  fs::create_directories(out / "1000");
  std::ofstream(out / "worlds" / "seed_1000.info.yaml")
      << "name: gen_drop_1000\nfamily: drop\nhas_barrier: true\nbeyond_volume_m3: 300.0\n";
  std::ofstream(out / "1000" / "metrics.json")
      << R"({"deployment": {"declared": true, "time_s": 41.5, "distance_to_barrier_m": 0.4},
            "handoff": {"payload_to_map_ratio": 0.0002},
            "coverage": {"combined_m3": 812.0, "combined_to_ground_ratio": 1.7,
                         "deployment_region_fraction": 0.91},
            "ground": {"stuck": false, "stuck_events": [], "falls": 0}, "realtime_factor": 0.5})";
  std::ofstream(out / "1001.failed") << "scripts/demo failed (see log)";
  Result r = bench("--seeds 1000-1001 --tabulate --out " + out.string());
  EXPECT_EQ(r.code, 1) << r.output;
  const std::string table = readFile(out / "world_bench.md");
  EXPECT_NE(table.find("| 1000 | drop | yes | 300 | yes | 0.40 | 42 | 0 | no (0) | 91.0 %"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("| 1001 | mixed | no | n/a | FAILED: scripts/demo failed (see log) |"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("| runs completed | 1 | 2 | 2 | MISSED |"), std::string::npos) << table;
  EXPECT_NE(
      table.find(
          "| barrier worlds: zone within 2 m of a true barrier (>= 90 %) | 1 | 1 | 1 | met |"),
      std::string::npos)
      << table;
  // With the failed seed left out every target is met: exit 0.
  r = bench("--seeds 1000 --tabulate --out " + out.string());
  EXPECT_EQ(r.code, 0) << r.output;
}

}  // namespace
