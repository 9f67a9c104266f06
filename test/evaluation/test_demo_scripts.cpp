// scripts/demo's argument handling (--dry-run: the commands it would run) and
// scripts/mission_seeds --tabulate on metrics.json files written here.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct Result {
  int code = -1;
  std::string output;
};

Result run(const std::string& script, const std::string& args) {
  Result r;
  FILE* p = popen(
      (std::string(ME_SOURCE_DIR) + "/scripts/" + script + " " + args + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[512];
  while (fgets(buf, sizeof buf, p)) r.output += buf;
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

bool has(const Result& r, const std::string& s) { return r.output.find(s) != std::string::npos; }

TEST(Demo, DryRunShowsTheLaunchArguments) {
  Result r = run("demo", "--dry-run --no-build");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(has(
      r,
      "roslaunch marsupial_explorer sim_mission.launch world:=stairs_gallery seed:=7 rviz:=false"))
      << r.output;
  EXPECT_FALSE(has(r, "scripts/build"));
  r = run("demo", "--dry-run --world tunnel_junction --seed 3 --rviz --out /tmp/me_demo_test/rep");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(has(r, "world:=tunnel_junction seed:=3 rviz:=true")) << r.output;
  EXPECT_TRUE(has(r, "scripts/setup && scripts/build"));
  EXPECT_TRUE(has(r, "report: /tmp/me_demo_test/rep"));
  EXPECT_TRUE(has(r, "_report_dir:=/tmp/me_demo_test/rep") ||
              has(r, "report_dir:=/tmp/me_demo_test/rep"));
  fs::remove_all("/tmp/me_demo_test");
  r = run("demo", "--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_TRUE(has(r, "--world W"));
}

TEST(Demo, BadArgumentsAreRefusedWithAReason) {
  Result r = run("demo", "--dry-run --seed abc");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r, "--seed must be a non-negative integer")) << r.output;
  r = run("demo", "--dry-run --world atlantis");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r, "no world 'atlantis'") && has(r, "stairs_gallery")) << r.output;
  r = run("demo", "--dry-run --frobnicate");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r, "unknown option '--frobnicate'")) << r.output;
  r = run("demo", "--dry-run --duration -5");
  EXPECT_EQ(r.code, 2);
  r = run("demo", "--dry-run --world");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r, "--world needs a value")) << r.output;
}

void writeMetrics(const fs::path& dir, double dist, bool stuck, double beyond, double ratio) {
  fs::create_directories(dir);
  std::ofstream(dir / "metrics.json")
      << R"({"deployment": {"declared": true, "time_s": 60,
    "distance_to_barrier_m": )"
      << dist << R"(}, "coverage": {"deployment_region_fraction": )" << beyond
      << R"(, "beyond_barrier_fraction": )" << 0.5 * beyond << R"(, "combined_to_ground_ratio": )"
      << ratio << R"(}, "handoff": {"payload_to_map_ratio": 0.004},
    "ground": {"stuck": )"
      << (stuck ? "true" : "false") << R"(}, "realtime_factor": 1.1})";
}

TEST(MissionSeeds, TabulatesAndChecksTheTargets) {
  const fs::path dir = fs::temp_directory_path() / ("me_seeds_" + std::to_string(::getpid()));
  writeMetrics(dir / "seed_1", 0.4, false, 0.85, 1.8);
  writeMetrics(dir / "seed_2", 0.9, false, 0.91, 1.6);
  Result r = run("mission_seeds", "--tabulate --out " + dir.string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(has(r, "| 2 | yes | 0.90 | 60 | no | 0 | 91.0 % | 45.5 % | 1.60 | 0.400 % | 1.10 |"))
      << r.output;
  EXPECT_TRUE(has(r, "| ground robot never fell (0 falls) | 2 / 2 | 2 | met |")) << r.output;
  EXPECT_TRUE(fs::exists(dir / "summary.md"));
  writeMetrics(dir / "seed_3", 3.5, true, 0.5, 1.2);
  r = run("mission_seeds", "--tabulate --out " + dir.string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_TRUE(has(r, "| ground robot never stuck | 2 / 3 | 3 | MISSED |")) << r.output;
  r = run("mission_seeds", "--tabulate --out " + (dir / "empty").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(has(r, "no seed_*/metrics.json")) << r.output;
  r = run("mission_seeds", "--seeds 0 --tabulate");
  EXPECT_EQ(r.code, 2);
  fs::remove_all(dir);
}

}  // namespace
