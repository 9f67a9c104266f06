// Builds the local graph G_L (paper §III-C): nodes sampled in a box around the robot — on the
// terrain surface (ground mode) or in free 3D space (aerial mode) — joined to kd-tree neighbours
// by collision-free edges. Root (index 0) = the robot's state. Not thread-safe (owns an RNG).
#pragma once

#include "marsupial_explorer/planning/indexed_graph.h"
#include "marsupial_explorer/planning/keep_out.h"
#include "marsupial_explorer/planning/map_interfaces.h"

#include <cstdint>
#include <functional>
#include <random>
#include <vector>

namespace me {

struct LocalGraphConfig {
  PlannerMode mode = PlannerMode::kGround;
  double half_extent_xy_m = 10.0;   //!< the local box is 2·this wide in x and y [m]
  double half_extent_z_m = 3.0;     //!< and 2·this tall around the robot [m]
  int max_nodes = 600;              //!< nodes in G_L besides the root
  int attempts_per_node = 6;        //!< sampling attempts = this · max_nodes
  double min_node_spacing_m = 0.4;  //!< closer samples are rejected [m]
  double neighbour_radius_m = 1.6;  //!< kd-tree radius for edges [m]
  //! ground: a root that none of its nearest max_neighbours joins, or whose edges lead to no
  //! frontier, tries every node within this radius (reachFurtherFromRoot) [m],
  //! >= neighbour_radius_m: past the ring around the robot that its LiDAR never sees before it
  //! has moved (the OS1's 45° on a Husky: about 1.7 m; world_gen seed 1100: the nearest nodes
  //! 1.7 m out, the robot never moved), and past nodes whose edges graze a wall beside it. Only
  //! then: longer root edges cut nearer to walls (docs/planner_tuning.md, "Known limits").
  //! = neighbour_radius_m: every node within the usual radius, no further
  double root_neighbour_radius_m = 2.5;
  int max_neighbours = 10;          //!< per node
  double collision_radius_m = 0.3;  //!< body sphere / capsule radius against the map [m]
  double node_height_m = 0.6;       //!< ground: node (body centre) height above the terrain [m]
  double max_edge_slope_rad = 0.9;  //!< ground: steepest edge (rise over run) kept [rad]
  //! ground: the footprint swept along an edge, checked at the floor against the terrain map
  //! (TerrainMap::floorObstructed) — what the capsule above passes by: low rocks, the foot of a
  //! wall. radius_m 0 = off. Default radius: the simulated Husky's 0.385 m disc and a diagonal
  //! cell (0.14 m) of margin (docs/graph_planner_node.md, "Floor clearance").
  FloorClearance floor;
  //! ground: an edge whose floor (the terrain map along it) steps by more than floor_step_m
  //! between neighbouring samples (a rock under the body, a ledge, a platform's side) is kept
  //! (it may be a barrier's path, as stairs are), but weighs step_edge_cost times its length in
  //! the searches, so paths go around such steps where they can. floor_step_m is the
  //! observed-floor rule's step limit (HierarchicalPlannerConfig sets it from floor_rule).
  double floor_step_m = 0.10;
  double step_edge_cost = 10.0;  //!< >= 1 (1: steps cost nothing extra)
  std::uint32_t seed = 1;        //!< sampling seed (deterministic graphs)
  //! samples snap to a world-fixed lattice of this spacing, so nodes recur across cycles and
  //! the gain cache reuses their Φ while their frustum is unchanged [m]; 0 = no lattice.
  //! Keep it above min_node_spacing_m.
  double sample_lattice_m = 0.5;
  //! aerial: a sampled node where the free span of the body's centre across an axis is below
  //! this along both other axes (a shaft, for the vertical axis; a crawlway or a window, for a
  //! level one) gets nodes along that axis at lattice spacing, each way as far as the space is
  //! free. Uniform samples fill space by its volume, so a shaft whose free column is a square
  //! metre or two across (the drone's centre stays 0.5 m off its wall) holds a node every metre
  //! or so, and a gap over neighbour_radius_m breaks its chain (held-out 2078: the drone's graph
  //! reached 5.5 m up a 6.5 m shaft, its top node stood alone, the drone turned back). A tunnel
  //! the drone's centre can cross by this much in both directions is open space. [m], >= 0;
  //! 0 = off.
  double passage_width_m = 0.0;
  //! neighbours by testing every pair instead of the kd-tree (the benchmark's baseline)
  bool brute_force_neighbours = false;
  void validate() const;
};

class LocalGraphBuilder {
 public:
  explicit LocalGraphBuilder(const LocalGraphConfig& config);

  /// Samples G_L around `robot`. `terrain` is required in ground mode (may be null in aerial
  /// mode). Node ids are taken from *next_id, which is advanced.
  IndexedGraph build(const PlanarPose& robot, const TerrainMap* terrain,
                     const VolumetricMap& volume, std::uint64_t* next_id);
  const LocalGraphConfig& config() const { return config_; }
  /// Ground mode: joins the root (node 0) of `g` to every node within root_neighbour_radius_m
  /// that it is not joined to yet and that rootEdgeAllowed admits, nearest first. Returns the
  /// number of edges added (0 in aerial mode). build() calls it for a root with no edge; the
  /// planner for a root whose edges lead to no frontier (the nearest nodes all on one side of
  /// the robot, the way on past the ring its LiDAR has not seen).
  std::size_t reachFurtherFromRoot(IndexedGraph* g, const TerrainMap* terrain,
                                   const VolumetricMap& volume) const;
  /// The edge rule of G_L (collision-free capsule; ground: not steeper than max_edge_slope_rad
  /// and clear at the floor of `terrain`, which may be null in aerial mode).
  bool edgeAllowed(const Vec3d& a, const Vec3d& b, const TerrainMap* terrain,
                   const VolumetricMap& volume) const;
  /// An edge from the root: as edgeAllowed, but a robot that already stands closer to the rock
  /// than the collision radius may still leave (its first radius checked at half the radius),
  /// one that stands by a rock at the floor may drive away from it, and a keep-out the robot
  /// stands in does not hold it.
  bool rootEdgeAllowed(const Vec3d& root, const Vec3d& b, const TerrainMap* terrain,
                       const VolumetricMap& volume) const;
  /// The search weight of an allowed edge a–b (node positions): its length, times
  /// step_edge_cost where its floor steps by more than floor_step_m (ground mode with a terrain
  /// map; otherwise the length).
  double edgeWeight(const Vec3d& a, const Vec3d& b, const TerrainMap* terrain) const;
  /// Places no node is sampled in and no edge crosses (keep_out.h); replaces the previous set.
  void setKeepOuts(std::vector<KeepOut> zones) { keep_outs_ = std::move(zones); }
  const std::vector<KeepOut>& keepOuts() const { return keep_outs_; }

 private:
  class SpacingGrid;
  bool sample(const PlanarPose& robot, const TerrainMap* terrain, const VolumetricMap& volume,
              Vec3d* out);
  /// Aerial: nodes along the narrow passages the sampled nodes of `g` stand in
  /// (passage_width_m), each passed to `add`.
  void followPassages(const PlanarPose& robot, const VolumetricMap& volume,
                      const SpacingGrid& spacing, IndexedGraph* g,
                      const std::function<void(const Vec3d&)>& add);

  bool edgeClear(const Vec3d& a, const Vec3d& b, const VolumetricMap& volume) const;
  /// Ground mode: the floor check of a–b (node positions), or true when it is off.
  bool floorClear(const Vec3d& a, const Vec3d& b, const TerrainMap* terrain, bool from_root) const;

  LocalGraphConfig config_;
  std::mt19937 rng_;
  std::vector<KeepOut> keep_outs_;
};

}  // namespace me
