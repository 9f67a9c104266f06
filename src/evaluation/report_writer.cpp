#include "marsupial_explorer/evaluation/report_writer.h"

#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/sim/top_down_render.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace me {
namespace {

namespace fs = std::filesystem;

const cv::Scalar kGroundColor(0, 140, 255);   // orange (BGR)
const cv::Scalar kAerialColor(255, 200, 0);   // sky blue
const cv::Scalar kCombinedColor(60, 60, 60);  // dark grey
const cv::Scalar kBeyondColor(200, 0, 200);   // magenta

std::string fmt(double v, int decimals = 2) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

/// 1, 2 or 5 × 10^k, giving about `n` ticks over `span`.
double niceStep(double span, int n) {
  const double raw = std::max(span, 1e-9) / n;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10.0 * p;
}

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.45,
          cv::Scalar color = {20, 20, 20}, int thickness = 1) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, color, thickness, cv::LINE_AA);
}

}  // namespace

void ReportWriter::Config::validate() const {
  check(map_resolution_m, GT, 0.0, "map_resolution_m");
  check(map_scale, GE, 1, "map_scale");
  check(plot_width_px, GE, 200, "plot_width_px");
  check(plot_height_px, GE, 150, "plot_height_px");
}

ReportWriter::ReportWriter(const World& world, const Config& config)
    : world_(&world), config_(config) {
  config_.validate();
}

void ReportWriter::writeCoveragePlot(const std::string& path, const CoverageTracker& cov,
                                     const MissionSummary& s) const {
  const int W = config_.plot_width_px, H = config_.plot_height_px;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 80, right = 20, top = 40, bottom = 55;
  const cv::Rect area(left, top, W - left - right, H - top - bottom);
  const auto& samples = cov.samples();
  const double t0 = std::isfinite(s.start_s) ? s.start_s : (samples.empty() ? 0.0 : samples[0].t_s);
  double t_max = std::isfinite(s.duration_s) ? s.duration_s : 0.0;
  double v_max = 0.0;
  for (const auto& c : samples) {
    t_max = std::max(t_max, c.t_s - t0);
    v_max = std::max(v_max, c.combined_m3);
  }
  t_max = std::max(t_max, 1.0);
  v_max = std::max(v_max * 1.08, 1.0);
  auto px = [&](double t, double v) {
    return cv::Point(area.x + static_cast<int>(std::lround(t / t_max * area.width)),
                     area.y + area.height - static_cast<int>(std::lround(v / v_max * area.height)));
  };
  // Grid, ticks and labels.
  const double tx = niceStep(t_max, 8), vy = niceStep(v_max, 6);
  for (double t = 0.0; t <= t_max + 1e-9; t += tx) {
    const cv::Point p = px(t, 0.0);
    cv::line(img, {p.x, area.y}, {p.x, area.y + area.height}, {230, 230, 230}, 1);
    text(img, fmt(t, tx < 1.0 ? 1 : 0), {p.x - 12, area.y + area.height + 18}, 0.42);
  }
  for (double v = 0.0; v <= v_max + 1e-9; v += vy) {
    const cv::Point p = px(0.0, v);
    cv::line(img, {area.x, p.y}, {area.x + area.width, p.y}, {230, 230, 230}, 1);
    text(img, fmt(v, vy < 1.0 ? 1 : 0), {6, p.y + 5}, 0.42);
  }
  cv::rectangle(img, area, {0, 0, 0}, 1);
  text(img, "mission time [s]", {area.x + area.width / 2 - 60, H - 12}, 0.5);
  text(img, "explored [m^3]", {6, 22}, 0.5);
  text(img, "Explored free volume (" + s.world + ", " + fmt(s.voxel_size_m, 2) + " m voxels)",
       {area.x + 120, 22}, 0.55, {0, 0, 0}, 1);
  // Deployment and handoff instants.
  auto vline = [&](double t, const std::string& label, cv::Scalar color, int row) {
    if (!std::isfinite(t)) return;
    const cv::Point p = px(t, 0.0);
    for (int y = area.y; y < area.y + area.height; y += 8) {
      cv::line(img, {p.x, y}, {p.x, std::min(y + 4, area.y + area.height)}, color, 1);
    }
    int baseline = 0;
    const int w = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, 0.4, 1, &baseline).width;
    const int x = p.x + 4 + w < area.x + area.width ? p.x + 4 : p.x - 4 - w;
    text(img, label, {x, area.y + 14 + 16 * row}, 0.4, color);
  };
  vline(s.deployment_time_s, "deployment", {0, 0, 200}, 0);
  vline(s.handoff_time_s, "handoff", {0, 120, 0}, 1);
  // Curves.
  struct Curve {
    const char* name;
    cv::Scalar color;
    double CoverageSample::*field;
  };
  // "both" first and wider: the ground curve lies on it until the aerial robot flies.
  const Curve curves[] = {
      {"both", kCombinedColor, &CoverageSample::combined_m3},
      {"ground", kGroundColor, &CoverageSample::ground_m3},
      {"aerial", kAerialColor, &CoverageSample::aerial_m3},
      {"aerial beyond barrier", kBeyondColor, &CoverageSample::beyond_aerial_m3}};
  for (const Curve& c : curves) {
    std::vector<cv::Point> pts;
    for (const auto& smp : samples) pts.push_back(px(smp.t_s - t0, smp.*(c.field)));
    const int width = &c == &curves[0] ? 5 : 2;
    if (pts.size() >= 2) cv::polylines(img, pts, false, c.color, width, cv::LINE_AA);
  }
  // Legend, top-left inside the plot.
  int ly = area.y + 30;
  cv::rectangle(img, {area.x + 8, ly - 16}, {area.x + 200, ly + 4 * 18 - 10}, {255, 255, 255},
                cv::FILLED);
  cv::rectangle(img, {area.x + 8, ly - 16}, {area.x + 200, ly + 4 * 18 - 10}, {120, 120, 120}, 1);
  for (const Curve& c : curves) {
    cv::line(img, {area.x + 14, ly - 4}, {area.x + 40, ly - 4}, c.color, 3, cv::LINE_AA);
    text(img, c.name, {area.x + 46, ly}, 0.45);
    ly += 18;
  }
  if (!cv::imwrite(path, img)) throw std::runtime_error("cannot write '" + path + "'");
}

void ReportWriter::writeMap(const std::string& path, const MissionMetrics& metrics,
                            const CoverageTracker& cov, const MissionSummary& s) const {
  TopDownConfig tc;
  tc.resolution_m = config_.map_resolution_m;
  const TopDownImage td = renderTopDown(*world_, tc, &metrics.reachability());
  cv::Mat rgb(td.height, td.width, CV_8UC3, const_cast<std::uint8_t*>(td.rgb.data()));
  cv::Mat small, img;
  cv::cvtColor(rgb, small, cv::COLOR_RGB2BGR);
  const int k = config_.map_scale;
  cv::resize(small, img, cv::Size(), k, k, cv::INTER_NEAREST);
  const int legend_h = 70;
  cv::copyMakeBorder(img, img, 0, legend_h, 0, 0, cv::BORDER_CONSTANT, {0, 0, 0});
  const double m_per_px = td.resolution_m / k;
  auto px = [&](const Vec3d& p) {
    return cv::Point(static_cast<int>((p.x() - td.origin_m.x()) / m_per_px),
                     static_cast<int>((td.origin_m.y() - p.y()) / m_per_px));
  };
  // Graph nodes and frontiers.
  for (int r = 0; r < kNumEvalRobots; ++r) {
    const cv::Scalar c = r == 0 ? cv::Scalar(200, 200, 200) : cv::Scalar(255, 240, 180);
    for (const GraphPoint& n : metrics.graph(static_cast<EvalRobot>(r))) {
      if (n.frontier) {
        cv::circle(img, px(n.p_W), 5, {0, 255, 255}, 2, cv::LINE_AA);
      } else {
        cv::circle(img, px(n.p_W), 2, c, cv::FILLED);
      }
    }
  }
  // The true barrier: the boundary points that lead beyond it.
  for (const Vec3d& b : metrics.barrier()) cv::circle(img, px(b), 2, {255, 0, 255}, cv::FILLED);
  // Trajectories.
  for (int r = 0; r < kNumEvalRobots; ++r) {
    std::vector<cv::Point> pts;
    for (const Vec3d& p : cov.trajectory(static_cast<EvalRobot>(r))) pts.push_back(px(p));
    if (pts.size() >= 2) {
      cv::polylines(img, pts, false, r == 0 ? kGroundColor : kAerialColor, 2, cv::LINE_AA);
    }
    if (!pts.empty()) cv::circle(img, pts.front(), 4, {255, 255, 255}, cv::FILLED);
  }
  // Deployment zone and the nearest true barrier point.
  if (s.deployed) {
    const cv::Point z = px(s.deployment.p_W);
    cv::circle(img, z, 9, {0, 0, 255}, 2, cv::LINE_AA);
    cv::line(img, z + cv::Point(-6, -6), z + cv::Point(6, 6), {0, 0, 255}, 2);
    cv::line(img, z + cv::Point(-6, 6), z + cv::Point(6, -6), {0, 0, 255}, 2);
    if (s.nearest_barrier_W.allFinite()) {
      cv::line(img, z, px(s.nearest_barrier_W), {255, 255, 255}, 1, cv::LINE_AA);
    }
    text(img, "zone " + fmt(s.distance_to_barrier_m, 2) + " m from barrier", z + cv::Point(12, -10),
         0.45, {255, 255, 255});
  }
  // Legend.
  int y = img.rows - legend_h + 18;
  auto item = [&](int x, cv::Scalar c, const std::string& name, int kind) {
    if (kind == 0) cv::line(img, {x, y - 5}, {x + 24, y - 5}, c, 3);
    if (kind == 1) cv::circle(img, {x + 12, y - 5}, 5, c, 2);
    if (kind == 2) cv::rectangle(img, {x + 6, y - 11}, {x + 18, y + 1}, c, cv::FILLED);
    text(img, name, {x + 30, y}, 0.45, {255, 255, 255});
  };
  item(8, kGroundColor, "ground trajectory", 0);
  item(200, kAerialColor, "aerial trajectory", 0);
  item(390, {0, 255, 255}, "frontier", 1);
  item(500, {0, 0, 255}, "deployment zone", 1);
  item(680, {255, 0, 255}, "true barrier (dots; thin: deployment boundary)", 2);
  y += 22;
  text(img,
       "floors: green optimal, yellow rough, blue undesirable, red untraversable; checker = "
       "ground-reachable; grey/light dots = graph nodes",
       {8, y}, 0.4, {255, 255, 255});
  y += 20;
  text(img, s.world + "   1 px = " + fmt(m_per_px, 3) + " m", {8, y}, 0.4, {255, 255, 255});
  if (!cv::imwrite(path, img)) throw std::runtime_error("cannot write '" + path + "'");
}

std::string ReportWriter::markdown(const MissionSummary& s, const MissionMetrics& metrics) {
  std::ostringstream o;
  auto pct = [](double f) { return std::isfinite(f) ? fmt(100.0 * f, 1) + " %" : "n/a"; };
  o << "# Mission report: " << (s.world.empty() ? "(unnamed world)" : s.world) << "\n\n"
    << "Mission time " << fmt(s.duration_s, 1) << " s (sim), real-time factor "
    << fmt(s.realtime_factor, 2) << ". Definitions: docs/mission_evaluator.md.\n\n"
    << "| figure | value |\n|---|---|\n";
  if (s.deployed) {
    o << "| deployment zone declared | at " << fmt(s.deployment_time_s, 1) << " s, ("
      << fmt(s.deployment.p_W.x()) << ", " << fmt(s.deployment.p_W.y()) << ", "
      << fmt(s.deployment.p_W.z()) << ") m, id " << s.deployment.id << " |\n"
      << "| distance to the true barrier | " << fmt(s.distance_to_barrier_m) << " m |\n";
    if (!s.deployment.reason.empty()) o << "| zone reason | " << s.deployment.reason << " |\n";
  } else {
    o << "| deployment zone declared | no |\n";
  }
  o << "| zones declared | " << s.zones << " |\n"
    << "| handoff | "
    << (s.handoff_accepted ? "accepted at " + fmt(s.handoff_time_s, 1) + " s"
                           : (std::isfinite(s.handoff_time_s) ? "not accepted" : "none"))
    << " |\n"
    << "| handoff payload | " << fmt(s.payload_bytes, 0) << " B (" << s.payload_source << ") |\n"
    << "| map | " << fmt(s.map_bytes, 0) << " B (" << s.map_source << ") |\n"
    << "| payload / map | "
    << (std::isfinite(s.payload_to_map_ratio) ? fmt(100.0 * s.payload_to_map_ratio, 3) + " %"
                                              : "n/a")
    << " |\n"
    << "| free volume of the world | " << fmt(s.free_m3, 1) << " m³ |\n"
    << "| explored by the ground robot | " << fmt(s.ground_m3, 1) << " m³ |\n"
    << "| explored by the aerial robot | " << fmt(s.aerial_m3, 1) << " m³ |\n"
    << "| explored by both (union) | " << fmt(s.combined_m3, 1) << " m³ ("
    << fmt(s.combined_to_ground_ratio, 2) << "× the ground robot alone) |\n"
    << "| free volume beyond the barrier | " << fmt(s.beyond_m3, 1) << " m³ |\n"
    << "| … explored by the aerial robot | " << fmt(s.beyond_aerial_m3, 1) << " m³ ("
    << pct(s.beyond_barrier_fraction) << ") |\n";
  if (s.deployment_region >= 0) {
    o << "| … in the region beyond the deployment zone | " << pct(s.deployment_region_fraction)
      << " of " << fmt(s.deployment_region_m3, 1) << " m³ |\n";
  }
  o << "| ground robot stuck | " << (s.ground_stuck ? "**yes**" : "no") << " |\n"
    << "| ground robot falls (drove over a drop) | "
    << (s.fall_events.empty() ? std::string("0")
                              : "**" + std::to_string(s.fall_events.size()) + "**")
    << " |\n"
    << "| distance driven / flown | " << fmt(s.ground_distance_m, 1) << " m / "
    << fmt(s.aerial_distance_m, 1) << " m |\n\n"
    << "![coverage over time](coverage.png)\n\n![top-down map](map.png)\n\n";
  if (!s.fall_events.empty()) {
    o << "## Ground robot falls\n\n";
    for (const auto& e : s.fall_events) {
      o << "- " << fmt(e.t_s - s.start_s, 1) << " s: " << e.text << "\n";
    }
    o << "\n";
  }
  if (!s.stuck_events.empty()) {
    o << "## Ground robot stuck\n\n";
    for (const auto& e : s.stuck_events) {
      o << "- " << fmt(e.t_s - s.start_s, 1) << " s: " << e.text << "\n";
    }
    o << "\n";
  }
  o << "## Per-node CPU time\n\n";
  if (s.node_cpu.empty()) {
    o << "Not measured (offline replay without the evaluator's CPU records).\n\n";
  } else {
    o << "| node | CPU [s] | wall [s] | CPU / wall | CPU / sim s |\n|---|---|---|---|---|\n";
    for (const auto& c : s.node_cpu) {
      o << "| " << c.node << " | " << fmt(c.cpu_s) << " | " << fmt(c.wall_s, 1) << " | "
        << pct(c.wall_s > 0 ? c.cpu_s / c.wall_s : kNoValue) << " | "
        << fmt(c.sim_s > 0 ? c.cpu_s / c.sim_s : kNoValue, 3) << " |\n";
    }
    o << "\n";
  }
  o << "## Timeline\n\n";
  const auto& log = metrics.statusLog();
  std::vector<std::pair<double, std::string>> lines;
  for (const auto& z : metrics.deployments()) {
    lines.emplace_back(z.t_s, "deployment zone " + std::to_string(z.id) +
                                  (z.reason.empty() ? "" : " (" + z.reason + ")"));
  }
  for (const auto& h : metrics.handoffs()) {
    lines.emplace_back(h.t_s, "handoff " + std::to_string(h.id) + " " + h.outcome +
                                  (h.message.empty() ? "" : ": " + h.message));
  }
  for (const auto& e : log) lines.emplace_back(e.t_s, e.source + " " + e.text);
  std::stable_sort(lines.begin(), lines.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  const std::size_t max_lines = 200;
  for (std::size_t i = 0; i < lines.size() && i < max_lines; ++i) {
    o << "- " << fmt(lines[i].first - s.start_s, 1) << " s: " << lines[i].second << "\n";
  }
  if (lines.size() > max_lines) o << "- … " << lines.size() - max_lines << " more\n";
  if (lines.empty()) o << "No status, zone or handoff messages.\n";
  if (!s.notes.empty()) {
    o << "\n## Notes\n\n";
    for (const auto& n : s.notes) o << "- " << n << "\n";
  }
  return o.str();
}

std::vector<std::string> ReportWriter::write(const std::string& dir, const MissionMetrics& metrics,
                                             const CoverageTracker& coverage) const {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw std::runtime_error("cannot create the report directory '" + dir + "'");
  }
  const MissionSummary s = metrics.summarize(coverage);
  const fs::path d(dir);
  const std::string json = (d / "metrics.json").string(), md = (d / "report.md").string();
  const std::string plot = (d / "coverage.png").string(), map = (d / "map.png").string();
  auto writeText = [](const std::string& path, const std::string& content) {
    std::ofstream f(path);
    f << content;
    if (!f) throw std::runtime_error("cannot write '" + path + "'");
  };
  writeText(json, metricsJson(s));
  writeText(md, markdown(s, metrics));
  writeCoveragePlot(plot, coverage, s);
  writeMap(map, metrics, coverage, s);
  return {md, json, plot, map};
}

}  // namespace me
