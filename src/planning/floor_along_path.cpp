#include "marsupial_explorer/planning/floor_along_path.h"

#include "marsupial_explorer/common/config_check.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace me {

void FloorRuleConfig::validate() const {
  check(step_m, GT, 0.0, "step_m");
  check(max_gap_m, GE, 0.0, "max_gap_m");
  check(max_step_m, GT, 0.0, "max_step_m");
  check(track_offset_m, GE, 0.0, "track_offset_m");
  check(reach_ahead_m, GE, 0.0, "reach_ahead_m");
  check(clearance_m, GE, 0.0, "clearance_m");
}

const char* floorEndKindName(FloorEnd::Kind k) {
  switch (k) {
    case FloorEnd::Kind::kNone:
      return "none";
    case FloorEnd::Kind::kUnobserved:
      return "unobserved floor";
    case FloorEnd::Kind::kDrop:
      return "drop";
    case FloorEnd::Kind::kRise:
      return "rise";
  }
  return "unknown";
}

namespace {

/// The floor along one line, fed sample by sample. The centre line compares each sample with its
/// own last known one; a wheel track compares it with the centre line's floor at the same
/// station (a ledge or a low step beside the path). Unknown stretches are judged alike on both.
class FloorLine {
 public:
  FloorLine(const FloorRuleConfig& c, bool against_itself) : c_(c), own_(against_itself) {}

  /// The floor's end at this sample (path length s, floor height h; `centre`: the centre line's
  /// floor there, used by a track), if it ends here.
  std::optional<FloorEnd> sample(double s, const std::optional<double>& h,
                                 const std::optional<double>& centre = std::nullopt) {
    if (!h) {
      if (!last_) return std::nullopt;  // not yet on seen floor
      if (!gap_start_) gap_start_ = s;
      if (s - *gap_start_ > c_.max_gap_m) return end(*gap_start_, FloorEnd::Kind::kUnobserved);
      return std::nullopt;
    }
    const std::optional<double> reference = own_ ? last_ : centre;
    if (reference) {
      const double change = *h - *reference;
      const double at = gap_start_ ? *gap_start_ : s;
      if (change < -c_.max_step_m) return end(at, FloorEnd::Kind::kDrop);
      if (change > c_.max_step_m) return end(at, FloorEnd::Kind::kRise);
    }
    last_ = h;
    gap_start_.reset();
    return std::nullopt;
  }
  /// The end at the line's end: a stretch of unknown floor that runs to it.
  std::optional<FloorEnd> finish() const {
    if (gap_start_) return end(*gap_start_, FloorEnd::Kind::kUnobserved);
    return std::nullopt;
  }

 private:
  static FloorEnd end(double at, FloorEnd::Kind kind) {
    FloorEnd e;
    e.at_m = at;
    e.kind = kind;
    return e;
  }
  const FloorRuleConfig& c_;
  bool own_;
  std::optional<double> last_;       // height of the last known sample
  std::optional<double> gap_start_;  // path length where the current unknown stretch began
};

/// The unit normal (left) of the xy direction a→b, or zero for a vertical or empty segment.
Vec3d leftOf(const Vec3d& a, const Vec3d& b) {
  const Vec2d d = (b - a).head<2>();
  const double n = d.norm();
  return n > 1e-9 ? Vec3d(-d.y() / n, d.x() / n, 0.0) : Vec3d::Zero();
}

}  // namespace

FloorEnd floorEndAlong(const Path3d& path, const TerrainMap& terrain,
                       const FloorRuleConfig& config) {
  config.validate();
  FloorLine centre(config, true);
  const bool tracks = config.track_offset_m > 0.0;
  FloorLine left(config, false), right(config, false);
  const auto at = [&](const Vec3d& p) { return terrain.groundHeight(p.x(), p.y(), p.z()); };
  // One station: the centre line's floor, then the tracks' against it; the earliest end counts.
  const auto station = [&](double s, const Vec3d& p, const Vec3d& side) -> std::optional<FloorEnd> {
    const std::optional<double> hc = at(p);
    std::optional<FloorEnd> e = centre.sample(s, hc);
    if (tracks) {
      for (auto [line, sign] : {std::pair<FloorLine*, double>{&left, 1.0}, {&right, -1.0}}) {
        const std::optional<FloorEnd> t =
            line->sample(s, at(p + side * (sign * config.track_offset_m)), hc);
        if (t && (!e || t->at_m < e->at_m)) e = t;
      }
    }
    return e;
  };
  // The segments, and the footprint's reach past the last node along the last heading.
  Path3d pts = path;
  if (path.size() >= 2 && config.reach_ahead_m > 0.0) {
    const Vec3d d = path.back() - path[path.size() - 2];
    const double run = d.head<2>().norm();
    if (run > 1e-9) {
      pts.push_back(path.back() + Vec3d(d.x(), d.y(), 0.0) * (config.reach_ahead_m / run));
    }
  }
  double s0 = 0.0;  // path length at the current segment's start
  for (std::size_t k = 0; k < pts.size(); ++k) {
    if (!pts[k].allFinite()) {
      FloorEnd bad;
      bad.at_m = s0;
      bad.kind = FloorEnd::Kind::kUnobserved;
      return bad;
    }
    if (k == 0) {
      const Vec3d side = pts.size() > 1 ? leftOf(pts[0], pts[1]) : Vec3d::Zero();
      if (const auto e = station(0.0, pts[0], side)) return *e;
      continue;
    }
    const Vec3d a = pts[k - 1], b = pts[k];
    const Vec3d side = leftOf(a, b);
    const double len = (b - a).norm();
    const int pieces = std::max(1, static_cast<int>(std::ceil(len / config.step_m)));
    for (int i = 1; i <= pieces; ++i) {
      const double t = static_cast<double>(i) / pieces;
      if (const auto e = station(s0 + len * t, a + (b - a) * t, side)) return *e;
    }
    s0 += len;
  }
  FloorEnd first;
  for (const auto& e : {centre.finish(), left.finish(), right.finish()}) {
    if (e && e->at_m < first.at_m) first = *e;
  }
  if (!tracks) first = centre.finish().value_or(FloorEnd{});
  return first;
}

std::size_t drivableNodes(const Path3d& path, double drivable_m) {
  if (path.empty()) return 0;
  std::size_t n = 1;
  double along = 0.0;
  for (; n < path.size(); ++n) {
    along += (path[n] - path[n - 1]).norm();
    if (!(along <= drivable_m)) break;
  }
  return n;
}

}  // namespace me
