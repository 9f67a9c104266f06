// A world file's content as plain values (the keys of docs/worlds.md), and its YAML text: what the
// world generator builds and writes. World::fromYamlString reads the text back. Values only;
// thread-safe.
#pragma once

#include "marsupial_explorer/common/types.h"
#include "marsupial_explorer/sim/material.h"

#include <string>
#include <vector>

namespace me {

struct WorldSpec {
  struct Tunnel {
    std::string name;
    std::vector<Vec3d> points;  //!< floor centreline [m]
    double width_m = 4.0;
    double height_m = 2.8;
    double wall_roughness_m = 0.0;
    Material floor = Material::kDirt;
  };
  struct Junction {
    Vec3d center = Vec3d::Zero();  //!< centre of the floor disc [m]
    double radius_m = 2.0;
    double height_m = 3.0;
    Material floor = Material::kDirt;
  };
  struct Chamber {
    std::string name;
    Vec3d min = Vec3d::Zero(), max = Vec3d::Zero();  //!< corners before the yaw [m]
    double yaw_deg = 0.0;
    Material floor = Material::kDirt;
  };
  struct Shaft {
    Vec2d center = Vec2d::Zero();
    double z_min_m = 0.0, z_max_m = 1.0;
    double radius_m = 1.0;
  };
  struct Pit {
    std::string name;
    Vec3d center = Vec3d::Zero();  //!< centre of the opening, z = the surrounding floor [m]
    Vec2d size_m = Vec2d::Ones();  //!< opening before the yaw [m]
    double depth_m = 1.0;
    double yaw_deg = 0.0;
  };
  struct Stairs {
    Vec3d start = Vec3d::Zero();  //!< centre of the first riser's foot [m]
    double yaw_deg = 0.0;         //!< direction the flight rises in
    double rise_m = 0.2, run_m = 0.27;
    int count = 10;
    double width_m = 4.0;
    double landing_m = 0.0;
    Material material = Material::kConcrete;
  };
  struct Rubble {
    enum class Shape { kBox, kBoulder };
    Shape shape = Shape::kBoulder;
    Vec3d center = Vec3d::Zero();
    Vec3d size_m = Vec3d::Ones();  //!< box only [m]
    double yaw_deg = 0.0;          //!< box only
    double radius_m = 0.4;         //!< boulder only [m]
    Material material = Material::kRubble;
  };
  struct Patch {
    std::string name;
    Material material = Material::kWater;
    std::vector<Vec2d> polygon;
    double z_min_m = -0.1, z_max_m = 0.1;
  };
  struct Checkpoint {
    std::string name;
    Vec3d position = Vec3d::Zero();
    bool ground_reachable = true;
  };

  std::string name;
  std::string description;
  std::vector<std::string> comments;  //!< header lines (without '#')
  int seed = 1;
  Vec3d start = Vec3d::Zero();
  double start_yaw_deg = 0.0;
  std::vector<Tunnel> tunnels;
  std::vector<Junction> junctions;
  std::vector<Chamber> chambers;
  std::vector<Shaft> shafts;
  std::vector<Pit> pits;
  std::vector<Stairs> stairs;
  std::vector<Rubble> rubble;
  std::vector<Patch> patches;
  std::vector<Vec2d> route;
  std::vector<Checkpoint> checkpoints;
};

/// The world file text (docs/worlds.md). Numbers are rounded to millimetres (and degrees to
/// 0.01°), so the same spec always gives the same bytes.
std::string toYaml(const WorldSpec& spec);

}  // namespace me
