// A synthetic subterranean world: free space carved out of rock by tunnels, chambers, pits and
// shafts, with stairs, ramps and rubble added back, and material patches on the floors. Exact ray
// casting through a uniform grid over the primitives, occupancy, signed distance and the floor
// levels of a vertical column. Immutable after finalize(); const methods are thread-safe.
#pragma once

#include "marsupial_explorer/common/types.h"
#include "marsupial_explorer/sim/material.h"
#include "marsupial_explorer/sim/primitive.h"

#include <optional>
#include <string>
#include <vector>

namespace me {

/// The first surface a ray meets.
struct Hit {
  double distance_m = 0.0;          //!< along the unit direction [m]
  Vec3d point_W = Vec3d::Zero();    //!< world frame [m]
  Vec3d normal_W = Vec3d::UnitZ();  //!< unit, pointing into free space
  Material material = Material::kRock;
  TerrainClass terrain_class = TerrainClass::kUntraversable;
  int primitive = -1;  //!< index into World::primitives(), -1 for the rock outside the world
};

/// A floor material override: upward-facing surfaces inside the polygon and z range.
struct MaterialPatch {
  std::string name;
  Material material = Material::kDirt;
  std::vector<Vec2d> polygon;  //!< simple polygon in the xy plane [m], either winding
  double z_min_m = -std::numeric_limits<double>::infinity();
  double z_max_m = std::numeric_limits<double>::infinity();
  bool contains(const Vec3d& p_W) const;
};

/// One free-space floor of a vertical column: where a robot could stand.
struct GroundLevel {
  double z_m = 0.0;          //!< floor height [m]
  double clearance_m = 0.0;  //!< free height above it [m]
  Vec3d normal_W = Vec3d::UnitZ();
  Material material = Material::kRock;
  TerrainClass terrain_class = TerrainClass::kUntraversable;
};

/// A named place with the expected ground-robot reachability, shipped with the world for tests.
struct Checkpoint {
  std::string name;
  Vec3d position_W = Vec3d::Zero();  //!< on the floor [m]
  bool ground_reachable = true;
};

/// Geometry settings of a World (declared outside the class so it can be a default argument).
struct WorldConfig {
  double grid_cell_m = 1.0;  //!< edge of the acceleration grid cells [m], > 0
  double margin_m = 0.5;     //!< rock kept around the carved volumes [m], >= 0
  //! raycast() tests every primitive instead of walking the grid (the benchmark baseline).
  bool naive_raycast = false;
  void validate() const;
};

class RayFan;

class World {
 public:
  using Config = WorldConfig;
  /// Metadata of a world file (not used by the geometry).
  struct Info {
    std::string name;
    std::string description;
    std::string source;  //!< file it was read from, or "<string>"
    std::uint64_t seed = 1;
    Vec3d start_W = Vec3d::Zero();  //!< ground robot start, on the floor [m]
    double start_yaw_rad = 0.0;
    std::vector<Vec2d> route;  //!< suggested ground route (waypoints, xy) [m]; may be empty
    std::vector<Checkpoint> checkpoints;
  };

  World() : World(Config()) {}
  explicit World(const Config& config);

  /// Reads a world file (format: docs/worlds.md). Throws std::runtime_error naming the file and
  /// the offending key for malformed input.
  static World fromYamlFile(const std::string& path, const Config& config = Config());
  static World fromYamlString(const std::string& yaml, const std::string& source = "<string>",
                              const Config& config = Config());

  // Building (before finalize()).
  void addCarve(Primitive p, Material floor = Material::kDirt, Material walls = Material::kRock);
  void addSolid(Primitive p, Material material);
  void addPatch(MaterialPatch patch);
  Info& info() { return info_; }
  /// The acceleration grid's size limit: the carved volume (plus margin) may span at most this
  /// many cells of grid_cell_m (2^24: 1 km x 1 km x 16 m at 1 m), so a world file with absurd
  /// coordinates is refused instead of allocating without bound.
  static constexpr double kMaxGridCells = 16777216.0;
  /// Builds the acceleration grid. Throws std::invalid_argument when nothing was carved or the
  /// carved volume is larger than kMaxGridCells allow.
  void finalize();

  const Info& info() const { return info_; }
  const Config& config() const { return config_; }
  const std::vector<Primitive>& primitives() const { return prims_; }
  const std::vector<MaterialPatch>& patches() const { return patches_; }
  /// Bounds of the modelled volume; everything outside is rock.
  const Aabb& bounds() const { return bounds_; }
  std::size_t numCarves() const { return carves_.size(); }
  std::size_t numSolids() const { return solids_.size(); }

  /// First surface along origin + t·direction, t in [0, max_range_m]; nullopt if none. A ray that
  /// starts inside matter hits at distance 0. `direction` need not be unit.
  std::optional<Hit> raycast(const Vec3d& origin_W, const Vec3d& direction_W,
                             double max_range_m) const;
  /// The same answer by testing every primitive (the benchmark baseline and test oracle).
  std::optional<Hit> raycastNaive(const Vec3d& origin_W, const Vec3d& direction_W,
                                  double max_range_m) const;

  /// True inside rock or a solid.
  bool isOccupied(const Vec3d& p_W) const;
  /// Signed distance to the nearest surface [m], positive in free space. Its zero level is the
  /// exact surface; away from it the magnitude is a lower bound (min/max combination of exact
  /// primitive distances).
  double signedDistance(const Vec3d& p_W) const;
  /// No rock and no solid within radius_m of centre_W: exact where signedDistance is only a
  /// bound. Where carved volumes join (a shaft rising from a tunnel's roof, 0.3 m of overlap),
  /// signedDistance is the larger of their inner distances, which is below the clearance a 0.35 m
  /// ball needs anywhere in the seam although the opening is 2.6 m wide. Then solids are checked
  /// by their exact distances and the carved union by its centre and 256 points on a sphere 3 %
  /// larger than the ball (0.08 m apart at 0.35 m; a ball that touches rock is refused).
  bool ballFree(const Vec3d& centre_W, double radius_m) const;
  /// The distance from p_W to rock or a solid where it is below up_to_m (ballFree bisected to
  /// 2 mm, a few mm short), else signedDistance (>= up_to_m); negative in rock as
  /// signedDistance.
  double clearance(const Vec3d& p_W, double up_to_m) const;
  /// The floors of the column at (x, y), bottom up (overlapping levels: stairs under a gallery).
  std::vector<GroundLevel> groundLevels(double x_m, double y_m) const;
  /// The material a surface point shows (patches override upward-facing floors).
  Material surfaceMaterial(int primitive, const Vec3d& p_W, const Vec3d& normal_W) const;

 private:
  friend class RayFan;  // casts many rays from one origin with the same arithmetic (ray_fan.h)
  struct Event;
  Hit makeHit(int prim, bool carve_exit, double t, const Ray& ray) const;
  std::vector<int> cellPrimitives(const Vec3i& cell) const;
  std::size_t cellKey(const Vec3i& cell) const;  //!< index of a cell in cell_begin_
  bool cellOf(const Vec3d& p, Vec3i* cell) const;

  Config config_;
  Info info_;
  std::vector<Primitive> prims_;
  std::vector<int> carves_, solids_;
  std::vector<MaterialPatch> patches_;
  struct PatchBox {  // xy bounds of a patch polygon: points outside are never contained
    double min_x, max_x, min_y, max_y;
  };
  std::vector<PatchBox> patch_boxes_;  // parallel to patches_
  Aabb bounds_;
  bool finalized_ = false;
  // Uniform grid: cell (ix, iy, iz) lists cell_index_[cell_begin_[c] .. cell_begin_[c + 1]).
  Vec3i dims_ = Vec3i::Zero();
  std::vector<std::uint32_t> cell_begin_;
  std::vector<std::uint32_t> cell_index_;
};

/// A ground route file: `waypoints: [[x, y], ...]` and optional `speed_mps` (docs/worlds.md).
struct RouteFile {
  std::vector<Vec2d> waypoints;
  double speed_mps = 0.0;  //!< 0 = not given
};
/// Reads a route file; throws std::runtime_error naming the file and key on malformed input.
RouteFile readRouteFile(const std::string& path);

/// A world given by name ("stairs_gallery" → <worlds_dir>/stairs_gallery.yaml) or by path (an
/// existing file, or anything ending in .yaml). Throws std::runtime_error listing the choices.
std::string resolveWorldFile(const std::string& name_or_path, const std::string& worlds_dir);

}  // namespace me
