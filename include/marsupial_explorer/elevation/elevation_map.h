// ElevationMap: the robot-centric 2.5D map M^E of paper §III-A (after Fankhauser et al. 2014).
// A fixed-size grid aligned with the map frame that follows the robot without copying: cell
// storage is addressed by the global cell index modulo the size (a 2D circular buffer), so moving
// only clears the cells that leave. Heights are fused Kalman-style with a range-dependent noise
// model and Mahalanobis gating; only points in a height band around the robot's ground count.
// Besides height and variance it stores the derived layers that TerrainRisk writes.
// Not thread-safe: one writer, readers synchronised by the caller.
#pragma once

#include "marsupial_explorer/common/polygon_raster.h"
#include "marsupial_explorer/common/traversability_grid.h"
#include "marsupial_explorer/common/types.h"

#include <array>
#include <cstddef>
#include <vector>

namespace me {

/// A rectangle of global cell indices [x_begin, x_end) × [y_begin, y_end); global index of a
/// point is floor(coordinate / resolution).
struct CellRegion {
  int x_begin = 0;
  int x_end = 0;
  int y_begin = 0;
  int y_end = 0;

  bool empty() const { return x_begin >= x_end || y_begin >= y_end; }
  std::size_t cellCount() const {
    return empty() ? 0 : static_cast<std::size_t>(x_end - x_begin) * (y_end - y_begin);
  }
  bool contains(int gx, int gy) const {
    return gx >= x_begin && gx < x_end && gy >= y_begin && gy < y_end;
  }
  /// Grows the region to contain cell (gx, gy).
  void include(int gx, int gy);
  /// Grows to contain another region (an empty one changes nothing).
  void include(const CellRegion& o);
  CellRegion dilated(int cells) const;
  CellRegion intersected(const CellRegion& o) const;
  bool operator==(const CellRegion& o) const {
    return x_begin == o.x_begin && x_end == o.x_end && y_begin == o.y_begin && y_end == o.y_end;
  }
};

/// Where the points of one integrate() call went. Every point is counted exactly once.
struct IntegrationStats {
  std::size_t received = 0;
  std::size_t fused = 0;         //!< fused into (or initialised) a cell
  std::size_t nonfinite = 0;     //!< NaN / inf coordinate: dropped
  std::size_t out_of_range = 0;  //!< closer than min_range_m or beyond max_range_m
  std::size_t outside_band = 0;  //!< outside the height band (ceilings, overhangs, pits)
  std::size_t outside_map = 0;   //!< outside the map's extent
  std::size_t gated = 0;         //!< rejected by the Mahalanobis gate (outliers)

  std::size_t dropped() const { return received - fused; }
  IntegrationStats& operator+=(const IntegrationStats& o);
};

/// A read-only view of one layer in circular storage: local cell (ix, iy) lives at
/// data[((iy + offset_y) mod size_y) · size_x + (ix + offset_x) mod size_x].
struct GridLayerView {
  GridGeometry geometry;  //!< origin = corner of local cell (0, 0) in the map frame
  const float* data = nullptr;
  int offset_x = 0;  //!< in [0, size_x)
  int offset_y = 0;  //!< in [0, size_y)
};

/// A view of a linear (unwrapped) grid layer, e.g. TraversabilityGrid::traversability.
GridLayerView viewOf(const TraversabilityGrid& grid, const std::vector<float>& layer);

class ElevationMap {
 public:
  enum Layer : int {
    kElevation = 0,   //!< [m], map frame
    kVariance,        //!< [m^2]
    kSlope,           //!< s [rad]
    kRoughness,       //!< r [m]
    kStep,            //!< h [m]
    kRisk,            //!< R, paper eq. 1
    kTraversability,  //!< T^g in [0, 1]
    kLayerCount
  };

  struct Config {
    double resolution_m = 0.04;                 //!< cell edge [m], in (0, 1]
    double length_x_m = 10.0;                   //!< map extent along x [m], >= 3 cells
    double length_y_m = 10.0;                   //!< map extent along y [m], >= 3 cells
    double min_range_m = 0.4;                   //!< nearer points are the robot itself [m], >= 0
    double max_range_m = 12.0;                  //!< farther points are dropped [m], > min_range_m
    double noise_base_m = 0.01;                 //!< height sigma at zero range [m], > 0
    double noise_per_range = 0.002;             //!< sigma growth per metre of range [m/m], >= 0
    double min_variance_m2 = 1e-6;              //!< floor of a fused variance [m^2], > 0
    double mahalanobis_threshold = 3.0;         //!< gate on |z - h| / sqrt(var_h + var_z), > 0
    double gated_variance_inflation_m2 = 1e-5;  //!< added per gated point [m^2], >= 0
    bool use_height_band = true;                //!< count only points in the band below
    double band_min_m = -1.0;                   //!< lowest point kept, relative to ground [m]
    double band_max_m = 1.0;                    //!< highest point kept, relative to ground [m]
    void validate() const;
  };

  explicit ElevationMap(const Config& config);

  const Config& config() const { return config_; }
  int sizeX() const { return size_x_; }
  int sizeY() const { return size_y_; }
  double resolution() const { return config_.resolution_m; }
  /// Global index of the map's local cell (0, 0).
  int originCellX() const { return gx0_; }
  int originCellY() const { return gy0_; }
  /// The map's extent in global cell indices.
  CellRegion region() const { return {gx0_, gx0_ + size_x_, gy0_, gy0_ + size_y_}; }
  /// Local grid geometry in the map frame (origin = corner of local cell (0, 0)).
  GridGeometry geometry() const;
  int globalIndex(double coordinate_m) const;

  /// Recentres the map on a point (snapped to the cell grid); cells that leave are cleared,
  /// the overlap keeps its data bit for bit. Returns the number of cells cleared.
  std::size_t moveTo(const Vec2d& center_m);
  /// Moves so that global cell (gx0, gy0) becomes local (0, 0).
  std::size_t moveToOriginCell(int gx0, int gy0);
  /// Clears every cell.
  void clear();

  /// Fuses points given in the sensor frame S; T_M_S maps them into the map frame, ground_z_m
  /// is the robot's ground height in the map frame (centre of the height band).
  IntegrationStats integrate(const Vec3f* points_S, std::size_t n, const Transform& T_M_S,
                             double ground_z_m);
  IntegrationStats integrate(const std::vector<Vec3f>& points_S, const Transform& T_M_S,
                             double ground_z_m) {
    return integrate(points_S.data(), points_S.size(), T_M_S, ground_z_m);
  }
  /// Fuses points already in the map frame with the zero-range noise and no range limits (for
  /// offline clouds). The band applies only when use_height_band is set.
  IntegrationStats integrateMapPoints(const Vec3f* points_M, std::size_t n, double ground_z_m);

  /// Sets one cell (global index) directly: for tests, loading, and analytic terrains.
  void setCell(int gx, int gy, float height_m, float variance_m2);

  bool inside(int gx, int gy) const {
    return gx >= gx0_ && gx < gx0_ + size_x_ && gy >= gy0_ && gy < gy0_ + size_y_;
  }
  /// Storage index of a global cell (which must be inside()).
  std::size_t storageIndex(int gx, int gy) const {
    return static_cast<std::size_t>(posMod(gy, size_y_)) * static_cast<std::size_t>(size_x_) +
           static_cast<std::size_t>(posMod(gx, size_x_));
  }
  float at(Layer layer, int gx, int gy) const { return layers_[layer][storageIndex(gx, gy)]; }
  float* layerData(Layer layer) { return layers_[layer].data(); }
  const float* layerData(Layer layer) const { return layers_[layer].data(); }
  GridLayerView view(Layer layer) const;

  /// Cells whose height changed since the last resetChangedRegion() (global indices).
  const CellRegion& changedRegion() const { return changed_; }
  void resetChangedRegion() { changed_ = CellRegion(); }

  /// Unwraps every layer into a linear grid (row-major from local cell (0, 0)).
  void toGrid(TraversabilityGrid* grid) const;

  static int posMod(int a, int n) {
    const int m = a % n;
    return m < 0 ? m + n : m;
  }

 private:
  void clearStorageColumn(int gx);
  void clearStorageRow(int gy);
  void clearCell(std::size_t index);
  bool fuse(const Vec3f& p_M, float variance_m2, IntegrationStats* stats);

  Config config_;
  int size_x_ = 0;
  int size_y_ = 0;
  int gx0_ = 0;
  int gy0_ = 0;
  double inv_resolution_ = 0.0;
  std::array<std::vector<float>, kLayerCount> layers_;
  CellRegion changed_;
};

}  // namespace me
