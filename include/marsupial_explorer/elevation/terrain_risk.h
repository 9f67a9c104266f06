// TerrainRisk: per-cell slope s, roughness r and step height h of an ElevationMap, the risk R
// (paper eq. 1) and the geometric traversability T^g. Slope and roughness come from a
// least-squares plane fit over a square window, computed from summed-area tables of the fit's
// moments; steps from a separable running min/max. The cost is O(cells updated), independent of
// the window sizes, and only the cells whose windows saw a changed height are recomputed.
// Not thread-safe (keeps scratch buffers).
#pragma once

#include "marsupial_explorer/elevation/elevation_map.h"

#include <vector>

namespace me {

/// The per-cell geometric terms and their combination.
struct TerrainTerms {
  float slope_rad = kUnknownF;
  float roughness_m = kUnknownF;
  float step_m = kUnknownF;
  float risk = kUnknownF;
  float traversability = kUnknownF;
};

class TerrainRisk {
 public:
  struct Config {
    double plane_window_m = 0.4;      //!< side of the plane-fit window [m] (odd cells, >= 3)
    double step_window_m = 0.3;       //!< side of the step (max - min) window [m] (odd, >= 3)
    double min_known_fraction = 0.3;  //!< known cells needed in a window, in (0, 1]
    double min_spread_cells2 = 0.1;   //!< smallest xy-scatter eigenvalue per point [cell^2], > 0
    bool retry_wider_window = true;   //!< retry a failed plane window at 2x half size,
                                      //!< needing the same number of known cells
    double s_crit_rad = 0.44;         //!< critical slope [rad], > 0
    double r_crit_m = 0.05;           //!< critical roughness [m], > 0
    double h_crit_m = 0.13;           //!< critical step height [m], > 0
    double w_s = 0.4;                 //!< weight of the slope term, >= 0
    double w_r = 0.3;                 //!< weight of the roughness term, >= 0
    double w_h = 0.3;                 //!< weights sum to 1
    void validate() const;
  };

  explicit TerrainRisk(const Config& config);
  const Config& config() const { return config_; }

  /// Half window sizes in cells at a resolution: window = 2·half + 1 cells.
  int planeHalfCells(double resolution_m) const;
  int stepHalfCells(double resolution_m) const;
  /// How far (in cells) a changed height reaches: the largest half window in use.
  int reachCells(double resolution_m) const;

  /// Recomputes the derived layers of every cell whose windows overlap `changed` (global
  /// indices); returns the number of cells written.
  std::size_t update(ElevationMap* map, const CellRegion& changed);
  /// update() over the map's changed region, which is then reset.
  std::size_t updateChanged(ElevationMap* map);
  /// update() over the whole map.
  std::size_t updateAll(ElevationMap* map) { return update(map, map->region()); }

  /// R and T^g of known terms (paper eq. 1 and T^g = 1 - R; any term past its critical value
  /// gives T^g = 0). A NaN term gives NaN.
  void combine(TerrainTerms* terms) const;

 private:
  friend std::size_t updateTerrainRiskNaive(const TerrainRisk& risk, ElevationMap* map,
                                            const CellRegion& changed);
  struct Moments {
    double n, x, y, z, xx, xy, yy, xz, yz, zz;
  };
  void gatherPatch(const ElevationMap& map, const CellRegion& in);
  void buildSummedAreaTable();
  void runningMinMax(int half);
  Moments windowMoments(int px, int py, int half) const;
  double windowCount(int px, int py, int half) const;
  TerrainTerms planeTerms(const Moments& m, double resolution_m, int window_cells) const;

  Config config_;
  // Scratch, sized to the last input region.
  int patch_w_ = 0;
  int patch_h_ = 0;
  float z_ref_ = 0.f;
  std::vector<float> patch_;  //!< heights minus z_ref_, NaN unknown
  std::vector<Moments> sat_;  //!< (w+1)·(h+1) summed-area table
  std::vector<float> row_max_, row_min_, max_, min_;
  std::vector<float> scratch_g_, scratch_h_;
};

/// The same layers by per-cell loops over each window (the reference and benchmark baseline):
/// cost O(cells · window^2).
std::size_t updateTerrainRiskNaive(const TerrainRisk& risk, ElevationMap* map,
                                   const CellRegion& changed);

}  // namespace me
