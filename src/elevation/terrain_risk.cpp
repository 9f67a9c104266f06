#include "marsupial_explorer/elevation/terrain_risk.h"

#include "marsupial_explorer/common/config_check.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace me {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

int halfCells(double window_m, double resolution_m) {
  return std::max(1, static_cast<int>(std::lround(0.5 * window_m / resolution_m)));
}

// Sliding max (or min) over [i - k, i + k] (clipped) of n elements, each a run of `lanes`
// contiguous floats (element j of lane l at in[j · lanes + l]): van Herk / Gil-Werman, three
// comparisons per element whatever the window. The input is padded with k `fill` values on each
// side; g holds prefix extremes within blocks of w = 2k + 1, h suffix extremes; the window
// [j, j + 2k] of the padded array is max(h[j], g[j + 2k]). Inner loops run over lanes (SIMD).
template <bool kMax>
void vanHerk(const float* in, int n, int k, int lanes, float fill, float* out, float* g, float* h) {
  const int w = 2 * k + 1;
  const int m = n + 2 * k;
  auto best = [](float a, float b) { return kMax ? std::max(a, b) : std::min(a, b); };
  auto padded = [&](int j, int l) { return j < k || j >= k + n ? fill : in[(j - k) * lanes + l]; };
  for (int j = 0; j < m; ++j) {
    float* gj = g + static_cast<std::size_t>(j) * lanes;
    if (j % w == 0) {
      for (int l = 0; l < lanes; ++l) gj[l] = padded(j, l);
    } else {
      const float* gp = gj - lanes;
      for (int l = 0; l < lanes; ++l) gj[l] = best(gp[l], padded(j, l));
    }
  }
  for (int j = m - 1; j >= 0; --j) {
    float* hj = h + static_cast<std::size_t>(j) * lanes;
    if (j % w == w - 1 || j == m - 1) {
      for (int l = 0; l < lanes; ++l) hj[l] = padded(j, l);
    } else {
      const float* hn = hj + lanes;
      for (int l = 0; l < lanes; ++l) hj[l] = best(hn[l], padded(j, l));
    }
  }
  for (int i = 0; i < n; ++i) {
    const float* hi = h + static_cast<std::size_t>(i) * lanes;
    const float* gi = g + static_cast<std::size_t>(i + 2 * k) * lanes;
    float* oi = out + static_cast<std::size_t>(i) * lanes;
    for (int l = 0; l < lanes; ++l) oi[l] = best(hi[l], gi[l]);
  }
}

}  // namespace

void TerrainRisk::Config::validate() const {
  check(plane_window_m, GT, 0.0, "plane_window_m");
  check(step_window_m, GT, 0.0, "step_window_m");
  check(min_known_fraction, GT, 0.0, "min_known_fraction");
  check(min_known_fraction, LE, 1.0, "min_known_fraction");
  check(min_spread_cells2, GT, 0.0, "min_spread_cells2");
  check(s_crit_rad, GT, 0.0, "s_crit_rad");
  check(s_crit_rad, LT, M_PI / 2, "s_crit_rad");
  check(r_crit_m, GT, 0.0, "r_crit_m");
  check(h_crit_m, GT, 0.0, "h_crit_m");
  check(w_s, GE, 0.0, "w_s");
  check(w_r, GE, 0.0, "w_r");
  check(w_h, GE, 0.0, "w_h");
  checkWeightsSum({w_s, w_r, w_h}, 1.0, 1e-6, "w_s + w_r + w_h");
}

TerrainRisk::TerrainRisk(const Config& config) : config_(config) { config_.validate(); }

int TerrainRisk::planeHalfCells(double resolution_m) const {
  return halfCells(config_.plane_window_m, resolution_m);
}

int TerrainRisk::stepHalfCells(double resolution_m) const {
  return halfCells(config_.step_window_m, resolution_m);
}

int TerrainRisk::reachCells(double resolution_m) const {
  const int plane = planeHalfCells(resolution_m) * (config_.retry_wider_window ? 2 : 1);
  return std::max(plane, stepHalfCells(resolution_m));
}

// Paper eq. 1: R = w_s s/s_crit + w_r r/r_crit + w_h h/h_crit; T^g = 1 - R, or 0 past a limit.
void TerrainRisk::combine(TerrainTerms* t) const {
  if (std::isnan(t->slope_rad) || std::isnan(t->roughness_m) || std::isnan(t->step_m)) {
    t->risk = kUnknownF;
    t->traversability = kUnknownF;
    return;
  }
  const double rs = t->slope_rad / config_.s_crit_rad;
  const double rr = t->roughness_m / config_.r_crit_m;
  const double rh = t->step_m / config_.h_crit_m;
  const double risk = config_.w_s * rs + config_.w_r * rr + config_.w_h * rh;
  t->risk = static_cast<float>(risk);
  const bool hard_limit = rs > 1.0 || rr > 1.0 || rh > 1.0;
  t->traversability = hard_limit ? 0.f : static_cast<float>(std::clamp(1.0 - risk, 0.0, 1.0));
}

std::size_t TerrainRisk::updateChanged(ElevationMap* map) {
  const CellRegion changed = map->changedRegion();
  map->resetChangedRegion();
  return update(map, changed);
}

void TerrainRisk::gatherPatch(const ElevationMap& map, const CellRegion& in) {
  patch_w_ = in.x_end - in.x_begin;
  patch_h_ = in.y_end - in.y_begin;
  patch_.resize(static_cast<std::size_t>(patch_w_) * patch_h_);
  const float* h = map.layerData(ElevationMap::kElevation);
  z_ref_ = kUnknownF;
  const int sx = map.sizeX();
  for (int py = 0; py < patch_h_; ++py) {
    // One storage row per patch row; the column wraps at most once.
    const float* row =
        h + map.storageIndex(in.x_begin, in.y_begin + py) - ElevationMap::posMod(in.x_begin, sx);
    int col = ElevationMap::posMod(in.x_begin, sx);
    float* dst = &patch_[static_cast<std::size_t>(py) * patch_w_];
    for (int px = 0; px < patch_w_; ++px) {
      const float z = row[col];
      if (++col == sx) col = 0;
      if (std::isnan(z_ref_) && !std::isnan(z)) z_ref_ = z;
      dst[px] = z;
    }
  }
  if (std::isnan(z_ref_)) z_ref_ = 0.f;
  for (float& z : patch_) z -= z_ref_;  // NaN stays NaN; centring keeps the z moments precise
}

void TerrainRisk::buildSummedAreaTable() {
  const int w1 = patch_w_ + 1;
  sat_.assign(static_cast<std::size_t>(w1) * (patch_h_ + 1), Moments{});
  for (int py = 0; py < patch_h_; ++py) {
    Moments row{};
    const Moments* above = &sat_[static_cast<std::size_t>(py) * w1];
    Moments* cur = &sat_[static_cast<std::size_t>(py + 1) * w1];
    for (int px = 0; px < patch_w_; ++px) {
      const float zf = patch_[static_cast<std::size_t>(py) * patch_w_ + px];
      if (!std::isnan(zf)) {
        const double x = px, y = py, z = zf;
        row.n += 1.0;
        row.x += x;
        row.y += y;
        row.z += z;
        row.xx += x * x;
        row.xy += x * y;
        row.yy += y * y;
        row.xz += x * z;
        row.yz += y * z;
        row.zz += z * z;
      }
      const Moments& a = above[px + 1];
      cur[px + 1] = {a.n + row.n,   a.x + row.x,   a.y + row.y,   a.z + row.z,   a.xx + row.xx,
                     a.xy + row.xy, a.yy + row.yy, a.xz + row.xz, a.yz + row.yz, a.zz + row.zz};
    }
  }
}

TerrainRisk::Moments TerrainRisk::windowMoments(int px, int py, int half) const {
  const int x0 = std::max(0, px - half), x1 = std::min(patch_w_, px + half + 1);
  const int y0 = std::max(0, py - half), y1 = std::min(patch_h_, py + half + 1);
  const std::size_t w1 = static_cast<std::size_t>(patch_w_) + 1;
  const Moments& a = sat_[y1 * w1 + x1];
  const Moments& b = sat_[y0 * w1 + x1];
  const Moments& c = sat_[y1 * w1 + x0];
  const Moments& d = sat_[y0 * w1 + x0];
  auto f = [&](double Moments::*m) { return a.*m - b.*m - c.*m + d.*m; };
  return {f(&Moments::n),  f(&Moments::x),  f(&Moments::y),  f(&Moments::z),  f(&Moments::xx),
          f(&Moments::xy), f(&Moments::yy), f(&Moments::xz), f(&Moments::yz), f(&Moments::zz)};
}

double TerrainRisk::windowCount(int px, int py, int half) const {
  const int x0 = std::max(0, px - half), x1 = std::min(patch_w_, px + half + 1);
  const int y0 = std::max(0, py - half), y1 = std::min(patch_h_, py + half + 1);
  const std::size_t w1 = static_cast<std::size_t>(patch_w_) + 1;
  return sat_[y1 * w1 + x1].n - sat_[y0 * w1 + x1].n - sat_[y1 * w1 + x0].n + sat_[y0 * w1 + x0].n;
}

// Least-squares plane z = a + b·u + c·v over the window's known cells (u, v in cells, centred):
// s = atan(|(b, c)| / resolution), r = sqrt(SSE / (n - 3)).
TerrainTerms TerrainRisk::planeTerms(const Moments& m, double resolution_m,
                                     int window_cells) const {
  TerrainTerms t;
  const double n = m.n;
  if (n < std::max(4.0, std::ceil(config_.min_known_fraction * window_cells - 1e-9))) return t;
  const double mx = m.x / n, my = m.y / n, mz = m.z / n;
  const double cuu = m.xx - m.x * mx, cuv = m.xy - m.x * my, cvv = m.yy - m.y * my;
  const double cuz = m.xz - m.x * mz, cvz = m.yz - m.y * mz, czz = m.zz - m.z * mz;
  const double det = cuu * cvv - cuv * cuv;
  const double tr = cuu + cvv;
  const double lambda_min = 0.5 * (tr - std::sqrt(std::max(0.0, tr * tr - 4.0 * det)));
  if (!(lambda_min >= config_.min_spread_cells2 * n)) return t;  // collinear: slope undefined
  const double b = (cvv * cuz - cuv * cvz) / det;
  const double c = (cuu * cvz - cuv * cuz) / det;
  const double sse = std::max(0.0, czz - b * cuz - c * cvz);
  t.slope_rad = static_cast<float>(std::atan(std::hypot(b, c) / resolution_m));
  t.roughness_m = static_cast<float>(std::sqrt(sse / (n - 3.0)));
  return t;
}

void TerrainRisk::runningMinMax(int half) {
  const std::size_t n = patch_.size();
  row_max_.resize(n);
  row_min_.resize(n);
  max_.resize(n);
  min_.resize(n);
  const std::size_t scratch =
      static_cast<std::size_t>(std::max(patch_w_, patch_h_) + 2 * half) * patch_w_;
  scratch_g_.resize(scratch);
  scratch_h_.resize(scratch);
  // Unknown cells take part as -inf (max) / +inf (min), i.e. not at all.
  std::vector<float>& lo = max_;  // reused as inputs before the column pass writes them
  std::vector<float>& hi = min_;
  for (std::size_t i = 0; i < n; ++i) {
    lo[i] = std::isnan(patch_[i]) ? -kInf : patch_[i];
    hi[i] = std::isnan(patch_[i]) ? kInf : patch_[i];
  }
  float* g = scratch_g_.data();
  float* h = scratch_h_.data();
  for (int py = 0; py < patch_h_; ++py) {  // rows: one lane each
    const std::size_t o = static_cast<std::size_t>(py) * patch_w_;
    vanHerk<true>(&lo[o], patch_w_, half, 1, -kInf, &row_max_[o], g, h);
    vanHerk<false>(&hi[o], patch_w_, half, 1, kInf, &row_min_[o], g, h);
  }
  // Columns: all columns at once, a row being one element of patch_w_ lanes.
  vanHerk<true>(row_max_.data(), patch_h_, half, patch_w_, -kInf, max_.data(), g, h);
  vanHerk<false>(row_min_.data(), patch_h_, half, patch_w_, kInf, min_.data(), g, h);
}

std::size_t TerrainRisk::update(ElevationMap* map, const CellRegion& changed) {
  const double res = map->resolution();
  const int hp = planeHalfCells(res);
  const int hs = stepHalfCells(res);
  const int hmax = reachCells(res);
  const CellRegion out = changed.dilated(hmax).intersected(map->region());
  if (out.empty()) return 0;
  const CellRegion in = out.dilated(hmax).intersected(map->region());
  gatherPatch(*map, in);
  buildSummedAreaTable();
  runningMinMax(hs);
  const int plane_cells = (2 * hp + 1) * (2 * hp + 1);
  const double step_needed =
      std::max(2.0, std::ceil(config_.min_known_fraction * (2 * hs + 1) * (2 * hs + 1) - 1e-9));
  float* layers[] = {map->layerData(ElevationMap::kSlope), map->layerData(ElevationMap::kRoughness),
                     map->layerData(ElevationMap::kStep), map->layerData(ElevationMap::kRisk),
                     map->layerData(ElevationMap::kTraversability)};
  for (int gy = out.y_begin; gy < out.y_end; ++gy) {
    const int py = gy - in.y_begin;
    for (int gx = out.x_begin; gx < out.x_end; ++gx) {
      const int px = gx - in.x_begin;
      const std::size_t p = static_cast<std::size_t>(py) * patch_w_ + px;
      TerrainTerms t;
      if (!std::isnan(patch_[p])) {
        t = planeTerms(windowMoments(px, py, hp), res, plane_cells);
        if (std::isnan(t.slope_rad) && config_.retry_wider_window) {
          t = planeTerms(windowMoments(px, py, 2 * hp), res, plane_cells);
        }
        if (!std::isnan(t.slope_rad) && windowCount(px, py, hs) >= step_needed) {
          t.step_m = max_[p] - min_[p];
        }
        combine(&t);
        if (std::isnan(t.traversability)) t = TerrainTerms();
      }
      const std::size_t i = map->storageIndex(gx, gy);
      layers[0][i] = t.slope_rad;
      layers[1][i] = t.roughness_m;
      layers[2][i] = t.step_m;
      layers[3][i] = t.risk;
      layers[4][i] = t.traversability;
    }
  }
  return out.cellCount();
}

}  // namespace me
