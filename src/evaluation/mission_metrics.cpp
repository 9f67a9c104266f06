#include "marsupial_explorer/evaluation/mission_metrics.h"

#include "marsupial_explorer/common/config_check.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>

namespace me {
namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

double pathLength(const std::vector<Vec3d>& pts) {
  double d = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i) d += (pts[i] - pts[i - 1]).norm();
  return d;
}

using Json = nlohmann::ordered_json;  // keys in the order written

Json vec(const Vec3d& p) { return Json::array({p.x(), p.y(), p.z()}); }

// A number, or null where it was not measured (NaN, infinity).
Json num(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

}  // namespace

void MissionMetrics::Config::validate() const {
  check(same_level_dz_m, GT, 0.0, "same_level_dz_m");
  check(region_search_m, GE, 0.0, "region_search_m");
}

MissionMetrics::MissionMetrics(const ReachabilityMap& reach, const FreeSpaceGrid& grid,
                               const Config& config)
    : reach_(&reach), config_(config), barrier_W_(grid.barrierPoints(reach.deployment_boundary_W)) {
  config_.validate();
}

void MissionMetrics::observeTime(double t) {
  if (!std::isfinite(t)) return;
  if (std::isnan(t_first_) || t < t_first_) t_first_ = t;
  if (std::isnan(t_last_) || t > t_last_) t_last_ = t;
}

void MissionMetrics::addDeployment(const DeploymentRecord& z) {
  if (!z.p_W.allFinite()) {
    note("a deployment zone with a non-finite pose was dropped");
    return;
  }
  observeTime(z.t_s);
  for (const auto& known : zones_) {
    if (known.id == z.id) return;
  }
  zones_.push_back(z);
}

void MissionMetrics::addHandoff(const HandoffRecord& r) {
  observeTime(r.t_s);
  handoffs_.push_back(r);
}

void MissionMetrics::setMapBytes(double bytes, const std::string& source) {
  map_bytes_ = bytes;
  map_source_ = source;
}

void MissionMetrics::setPayloadEstimate(double bytes, const std::string& source) {
  payload_estimate_ = bytes;
  payload_estimate_source_ = source;
}

bool MissionMetrics::statusSaysStuck(const std::string& text) {
  const std::string s = lower(text);
  for (std::size_t at = s.find("stuck"); at != std::string::npos; at = s.find("stuck", at + 5)) {
    // "stuck: false", "\"ground_stuck\": 0", "stuck=no" are key-value forms saying "not stuck".
    std::size_t i = at + 5;
    while (i < s.size() && (s[i] == '"' || s[i] == '_' || s[i] == ' ' || s[i] == ':' ||
                            s[i] == '=' || s[i] == '\'')) {
      ++i;
    }
    const std::string rest = s.substr(i, 5);
    if (rest.rfind("false", 0) == 0 || rest.rfind("no", 0) == 0 || rest.rfind("0", 0) == 0) {
      continue;
    }
    return true;
  }
  return false;
}

void MissionMetrics::addSimStatus(double t_s, const std::string& text, int stuck, bool fall) {
  observeTime(t_s);
  if (status_.empty() || status_.back().source != "sim" || status_.back().text != text) {
    status_.push_back({t_s, "sim", text});
  }
  if (fall) {
    if (falls_.empty() || falls_.back().text != text) falls_.push_back({t_s, "sim", text});
    return;  // a fall is its own event, not a stuck one
  }
  const bool is_stuck = stuck < 0 ? statusSaysStuck(text) : stuck > 0;
  if (is_stuck && (stuck_.empty() || stuck_.back().text != text)) {
    stuck_.push_back({t_s, "sim", text});
  }
}

void MissionMetrics::addPlannerStatus(EvalRobot r, double t_s, const std::string& text) {
  observeTime(t_s);
  std::string& last = last_status_[static_cast<int>(r)];
  if (last == text) return;
  last = text;
  status_.push_back({t_s, evalRobotName(r), text});
}

void MissionMetrics::note(const std::string& text) {
  if (std::find(notes_.begin(), notes_.end(), text) == notes_.end()) notes_.push_back(text);
}

double MissionMetrics::distanceToBarrier(const Vec3d& p, Vec3d* nearest) const {
  double best_level = kNoValue, best_any = kNoValue;
  Vec3d at_level = Vec3d::Constant(kNoValue), at_any = at_level;
  for (const Vec3d& b : barrier_W_) {
    const double d3 = (b - p).norm();
    if (!(d3 >= best_any)) {
      best_any = d3;
      at_any = b;
    }
    if (std::abs(b.z() - p.z()) <= config_.same_level_dz_m) {
      const double d2 = (b - p).head<2>().norm();
      if (!(d2 >= best_level)) {
        best_level = d2;
        at_level = b;
      }
    }
  }
  const bool level = std::isfinite(best_level);
  if (nearest) *nearest = level ? at_level : at_any;
  return level ? best_level : best_any;
}

void MissionMetrics::summarizeHandoff(MissionSummary* out) const {
  MissionSummary& s = *out;
  // Handoff: the first accepted record, else the first record.
  const HandoffRecord* h = nullptr;
  for (const auto& r : handoffs_) {
    if (r.outcome == "accepted") {
      h = &r;
      break;
    }
  }
  if (!h && !handoffs_.empty()) h = &handoffs_.front();
  if (h) {
    s.handoff_accepted = h->outcome == "accepted";
    s.handoff_time_s = h->t_s - t_first_;
  }
  if (h && std::isfinite(h->payload_bytes)) {
    s.payload_bytes = h->payload_bytes;
    s.payload_source = "handoff_log";
  } else if (std::isfinite(payload_estimate_)) {
    s.payload_bytes = payload_estimate_;
    s.payload_source = payload_estimate_source_;
  }
  double log_map = kNoValue;
  for (const auto& r : handoffs_) {
    if (std::isfinite(r.map_bytes)) log_map = r.map_bytes;
  }
  if (std::isfinite(log_map)) {
    s.map_bytes = log_map;
    s.map_source = "handoff_log";
  } else if (std::isfinite(map_bytes_)) {
    s.map_bytes = map_bytes_;
    s.map_source = map_source_;
  }
  if (s.map_bytes > 0.0) s.payload_to_map_ratio = s.payload_bytes / s.map_bytes;
}

void MissionMetrics::summarizeCoverage(const CoverageTracker& cov, MissionSummary* out) const {
  MissionSummary& s = *out;
  // Coverage.
  const FreeSpaceGrid& g = cov.grid();
  s.voxel_size_m = g.config().voxel_size_m;
  s.free_m3 = g.freeVolumeM3();
  s.beyond_m3 = g.beyondVolumeM3();
  s.ground_m3 = cov.exploredM3(EvalRobot::kGround);
  s.aerial_m3 = cov.exploredM3(EvalRobot::kAerial);
  s.combined_m3 = cov.combinedM3();
  if (s.ground_m3 > 0.0) s.combined_to_ground_ratio = s.combined_m3 / s.ground_m3;
  s.beyond_aerial_m3 = cov.beyondExploredM3(EvalRobot::kAerial);
  if (s.beyond_m3 > 0.0) s.beyond_barrier_fraction = s.beyond_aerial_m3 / s.beyond_m3;
  if (!s.deployed) return;
  // The region beyond the barrier nearest the zone: the one the handoff was about.
  const double step = g.config().voxel_size_m;
  const int n = static_cast<int>(std::ceil(config_.region_search_m / step));
  const Vec3i c = g.voxelOf(s.deployment.p_W);
  double best = kNoValue;
  for (int dz = -n; dz <= n; ++dz) {
    for (int dy = -n; dy <= n; ++dy) {
      for (int dx = -n; dx <= n; ++dx) {
        const std::int64_t v = g.index(c + Vec3i(dx, dy, dz));
        if (!g.isBeyondBarrier(v)) continue;
        const double d = (g.center(v) - s.deployment.p_W).norm();
        if (d <= config_.region_search_m && !(d >= best)) {
          best = d;
          s.deployment_region = g.region(v);
        }
      }
    }
  }
  // None that near (a shaft: its loft lies metres above the zone): the region whose way in
  // starts nearest the zone.
  if (s.deployment_region < 0) {
    s.deployment_region = g.regionEnteredNear(s.deployment.p_W, config_.region_search_m);
  }
  if (s.deployment_region >= 0) {
    const double voxels = static_cast<double>(g.regionVoxels(s.deployment_region));
    s.deployment_region_m3 = voxels * g.voxelVolume();
    s.deployment_region_fraction =
        cov.regionExplored(EvalRobot::kAerial, s.deployment_region) / voxels;
  }
}

MissionSummary MissionMetrics::summarize(const CoverageTracker& cov) const {
  MissionSummary s;
  s.world = world_;
  s.start_s = t_first_;
  s.end_s = t_last_;
  s.duration_s = t_last_ - t_first_;
  s.notes = notes_;

  // Deployment: the earliest zone.
  s.zones = zones_.size();
  if (!zones_.empty()) {
    s.deployed = true;
    s.deployment = *std::min_element(zones_.begin(), zones_.end(),
                                     [](const auto& a, const auto& b) { return a.t_s < b.t_s; });
    s.deployment_time_s = s.deployment.t_s - t_first_;
    s.distance_to_barrier_m = distanceToBarrier(s.deployment.p_W, &s.nearest_barrier_W);
  }

  summarizeHandoff(&s);
  summarizeCoverage(cov, &s);

  s.ground_stuck = !stuck_.empty();
  s.stuck_events = stuck_;
  s.fall_events = falls_;
  s.ground_distance_m = pathLength(cov.trajectory(EvalRobot::kGround));
  s.aerial_distance_m = pathLength(cov.trajectory(EvalRobot::kAerial));
  s.node_cpu = cpu_;
  s.realtime_factor = rtf_;
  return s;
}

std::string metricsJson(const MissionSummary& s) {
  Json j;
  j["world"] = s.world;
  j["mission"] = {{"start_time_s", num(s.start_s)}, {"duration_s", num(s.duration_s)}};

  Json& d = j["deployment"];
  d["declared"] = s.deployed;
  d["zones"] = static_cast<std::uint64_t>(s.zones);
  d["time_s"] = s.deployed ? num(s.deployment_time_s) : Json(nullptr);
  d["distance_to_barrier_m"] = num(s.distance_to_barrier_m);
  d["id"] = s.deployed ? Json(s.deployment.id) : Json(nullptr);
  d["position_m"] = s.deployed ? vec(s.deployment.p_W) : Json(nullptr);
  d["nearest_barrier_m"] =
      s.deployed && s.nearest_barrier_W.allFinite() ? vec(s.nearest_barrier_W) : Json(nullptr);
  d["reason"] = s.deployed ? Json(s.deployment.reason) : Json(nullptr);

  j["handoff"] = {{"accepted", s.handoff_accepted},
                  {"time_s", num(s.handoff_time_s)},
                  {"payload_bytes", num(s.payload_bytes)},
                  {"map_bytes", num(s.map_bytes)},
                  {"payload_to_map_ratio", num(s.payload_to_map_ratio)},
                  {"payload_source", s.payload_source},
                  {"map_source", s.map_source}};

  j["coverage"] = {{"voxel_size_m", num(s.voxel_size_m)},
                   {"free_m3", num(s.free_m3)},
                   {"ground_m3", num(s.ground_m3)},
                   {"aerial_m3", num(s.aerial_m3)},
                   {"combined_m3", num(s.combined_m3)},
                   {"combined_to_ground_ratio", num(s.combined_to_ground_ratio)},
                   {"beyond_barrier_m3", num(s.beyond_m3)},
                   {"beyond_barrier_aerial_m3", num(s.beyond_aerial_m3)},
                   {"beyond_barrier_fraction", num(s.beyond_barrier_fraction)},
                   {"deployment_region_m3", num(s.deployment_region_m3)},
                   {"deployment_region_fraction", num(s.deployment_region_fraction)}};

  // Status events as [{time_s after the start, status}].
  const auto eventList = [&s](const std::vector<StatusRecord>& records) {
    Json events = Json::array();
    for (const auto& e : records) {
      events.push_back({{"time_s", num(e.t_s - s.start_s)}, {"status", e.text}});
    }
    return events;
  };
  j["ground"] = {{"stuck", s.ground_stuck},
                 {"stuck_events", eventList(s.stuck_events)},
                 {"falls", s.fall_events.size()},
                 {"fall_events", eventList(s.fall_events)},
                 {"distance_m", num(s.ground_distance_m)}};
  j["aerial"] = {{"distance_m", num(s.aerial_distance_m)}};

  Json nodes = Json::array();
  for (const auto& c : s.node_cpu) {
    nodes.push_back({{"name", c.node},
                     {"cpu_s", num(c.cpu_s)},
                     {"wall_s", num(c.wall_s)},
                     {"cpu_per_sim_s", c.sim_s > 0.0 ? num(c.cpu_s / c.sim_s) : Json(nullptr)}});
  }
  j["nodes"] = std::move(nodes);
  j["realtime_factor"] = num(s.realtime_factor);
  j["notes"] = s.notes;
  return j.dump(2);
}

}  // namespace me
