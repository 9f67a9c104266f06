// ReportWriter: the report directory holds report.md, metrics.json and two readable PNGs.
#include "eval_worlds.h"

#include "marsupial_explorer/evaluation/report_writer.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace me {
namespace {

namespace fs = std::filesystem;

std::string readAll(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

Transform at(double x, double y, double z) {
  Transform T = Transform::Identity();
  T.translation() = Vec3d(x, y, z);
  return T;
}

TEST(ReportWriter, WritesTheReportFiles) {
  const auto& sg = test::StairsGallery::get();
  FreeSpaceGrid::Config gc;
  gc.voxel_size_m = 0.5;
  const FreeSpaceGrid grid(sg.world, sg.reach, gc);
  CoverageTracker cov(sg.world, grid, CoverageTracker::Config());
  MissionMetrics m(sg.reach, grid, MissionMetrics::Config());
  m.setWorldName("stairs_gallery");
  for (int i = 0; i <= 10; ++i) {
    cov.update(EvalRobot::kGround, 10.0 + 2 * i, at(2.0 + 2.7 * i, 0.0, 0.0));
    m.observeTime(10.0 + 2 * i);
  }
  m.addDeployment({28.0, 3, Vec3d(29.3, 0.0, 0.0), 0.3, "step"});
  m.addHandoff({29.0, 3, "accepted", 3000, 400000, "ok"});
  for (int i = 0; i < 8; ++i)
    cov.update(EvalRobot::kAerial, 30.0 + 2 * i, at(31.0 + 2 * i, 0.0, 4.2));
  m.observeTime(44.0);
  m.setGraph(EvalRobot::kGround, {{Vec3d(20.0, 0.0, 0.3), false}, {Vec3d(28.0, 0.5, 0.3), true}});
  m.note("no CPU figures in this test");

  const fs::path dir = fs::temp_directory_path() / ("me_report_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const ReportWriter writer(sg.world, ReportWriter::Config());
  const auto files = writer.write((dir / "nested").string(), m, cov);
  ASSERT_EQ(files.size(), 4u);
  for (const auto& f : files) {
    ASSERT_TRUE(fs::exists(f)) << f;
    EXPECT_GT(fs::file_size(f), 100u) << f;
  }
  const cv::Mat plot = cv::imread((dir / "nested" / "coverage.png").string());
  ASSERT_FALSE(plot.empty());
  EXPECT_EQ(plot.cols, ReportWriter::Config().plot_width_px);
  const cv::Mat map = cv::imread((dir / "nested" / "map.png").string());
  ASSERT_FALSE(map.empty());
  EXPECT_GT(
      map.cols,
      2 * static_cast<int>((sg.world.bounds().max.x() - sg.world.bounds().min.x()) / 0.1) - 4);
  const std::string md = readAll((dir / "nested" / "report.md").string());
  EXPECT_NE(md.find("# Mission report: stairs_gallery"), std::string::npos);
  EXPECT_NE(md.find("distance to the true barrier"), std::string::npos);
  EXPECT_NE(md.find("coverage.png"), std::string::npos);
  EXPECT_NE(md.find("no CPU figures in this test"), std::string::npos);
  EXPECT_NE(md.find("handoff 3 accepted"), std::string::npos);
  const YAML::Node j = YAML::LoadFile((dir / "nested" / "metrics.json").string());
  EXPECT_NEAR(j["handoff"]["payload_to_map_ratio"].as<double>(), 0.0075, 1e-12);
  EXPECT_TRUE(j["deployment"]["declared"].as<bool>());
  fs::remove_all(dir);
}

TEST(ReportWriter, UnwritableDirectoryIsAClearError) {
  const World world = test::hallWithPillar();
  const ReachabilityMap reach =
      Reachability(RobotModel::husky().reachabilityConfig()).compute(world, world.info().start_W);
  const FreeSpaceGrid grid(world, reach, FreeSpaceGrid::Config());
  const CoverageTracker cov(world, grid, CoverageTracker::Config());
  const MissionMetrics m(reach, grid, MissionMetrics::Config());
  const ReportWriter writer(world, ReportWriter::Config());
  try {
    writer.write("/proc/definitely/not/here", m, cov);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/proc/definitely/not/here"), std::string::npos);
  }
}

}  // namespace
}  // namespace me
