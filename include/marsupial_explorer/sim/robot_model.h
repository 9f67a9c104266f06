// Robot models of the simulation (ground: Husky A200; aerial: 0.5 m multirotor), their sensor
// mounts, odometry with optional drift, and a ground trajectory that follows waypoints on the
// true floor. Values and pure functions; OdometryModel is not thread-safe (it integrates).
#pragma once

#include "marsupial_explorer/common/types.h"
#include "marsupial_explorer/sim/ground_truth.h"
#include "marsupial_explorer/sim/reachability.h"
#include "marsupial_explorer/sim/world_builder.h"

#include <string>
#include <vector>

namespace me {

struct RobotModel {
  struct Config {
    std::string name = "husky";
    bool aerial = false;
    double length_m = 0.99;       //!< ground robot body [m]
    double width_m = 0.67;        //!< [m]
    double height_m = 0.39;       //!< [m]
    double diameter_m = 0.5;      //!< aerial robot, rotor tip to tip [m]
    double max_slope_deg = 25.0;  //!< ground robot [deg]
    double max_step_m = 0.10;     //!< ground robot [m]
    //! Sensor mounts relative to base_link (base_link: centre of the footprint, on the floor).
    Vec3d lidar_xyz_m = Vec3d(0.0, 0.0, 0.70);
    Vec3d camera_xyz_m = Vec3d(0.45, 0.0, 0.45);
    double camera_pitch_deg = 10.0;  //!< camera tilted down [deg]
    void validate() const;
  };
  Config config;

  static RobotModel husky();
  static RobotModel aerial();
  /// base_link → lidar (T_B_L) and base_link → camera optical frame (T_B_C, z forward, y down).
  Transform T_B_L() const;
  Transform T_B_C() const;
  /// Flood-fill settings for this robot (footprint disc = half width + 5 cm).
  Reachability::Config reachabilityConfig(double resolution_m = 0.1) const;
};

/// Odometry from true poses: increments perturbed by a scale error and a yaw random walk per metre.
class OdometryModel {
 public:
  struct Config {
    double scale_noise = 0.0;          //!< sigma of the per-increment scale error, >= 0
    double yaw_noise_rad_per_m = 0.0;  //!< sigma of the yaw error per metre driven, >= 0
    void validate() const;
  };
  OdometryModel(const Config& config, std::uint64_t seed);
  /// The odometry pose T_O_B for the next true pose T_W_B (T_O_B = T_W_B at the first call).
  Transform update(const Transform& T_W_B);

 private:
  Config config_;
  SplitMix64 rng_;
  bool started_ = false;
  Transform T_W_B_prev_ = Transform::Identity();
  Transform T_O_B_ = Transform::Identity();
};

/// A ground robot driving through waypoints at constant speed on the true floor.
class GroundTrajectory {
 public:
  struct Config {
    double speed_mps = 0.5;     //!< > 0
    double turn_blend_m = 0.6;  //!< yaw blends over this arc length around a waypoint [m]
    void validate() const;
  };
  /// waypoints (x, y) start at the first; heights come from the floor nearest start_z_m.
  GroundTrajectory(const GroundTruth& gt, const RobotModel& robot, std::vector<Vec2d> waypoints,
                   double start_z_m, const Config& config);
  double lengthM() const { return cumulative_.back(); }
  double durationS() const { return lengthM() / config_.speed_mps; }
  /// T_W_B at time t [s] after the start (stays at the end once reached).
  Transform pose(double t_s) const;
  /// Translational speed at t [m/s] (0 after the end).
  double speed(double t_s) const { return t_s < durationS() ? config_.speed_mps : 0.0; }

 private:
  const GroundTruth* gt_;
  RobotModel robot_;
  std::vector<Vec2d> wps_;
  std::vector<double> cumulative_;
  std::vector<double> floor_z_;  //!< floor height at dense samples along the path
  double sample_step_m_ = 0.05;
  Config config_;
};

}  // namespace me
