// Explored volume over time against a World's ground truth, per robot (ground, aerial) and for
// both: a free voxel of a FreeSpaceGrid is explored once a robot's range sensor has had line of
// sight to it (a sub-sampled fan of rays, ray-cast exactly in the World and walked through the
// voxels up to the first surface). Not thread-safe (update() integrates); const methods are.
#pragma once

#include "marsupial_explorer/evaluation/free_space_grid.h"
#include "marsupial_explorer/sim/world.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace me {

enum class EvalRobot : int { kGround = 0, kAerial = 1 };
constexpr int kNumEvalRobots = 2;
const char* evalRobotName(EvalRobot r);

/// The range sensor whose line of sight counts as "explored" (a LiDAR-like fan).
struct CoverageSensor {
  Vec3d offset_B_m = Vec3d(0.0, 0.0, 0.70);  //!< sensor origin in base_link [m]
  double max_range_m = 20.0;                 //!< > 0
  double vertical_fov_deg = 45.0;            //!< (0, 180]
  double vertical_center_deg = 0.0;          //!< elevation of the fan's middle [deg]
  double horizontal_fov_deg = 360.0;         //!< (0, 360], centred on base_link +x
  int rays_vertical = 16;                    //!< >= 1
  int rays_horizontal = 384;                 //!< >= 1 (successive views fill the gaps)
  void validate(const std::string& prefix) const;
};

/// Totals after one update [m³].
struct CoverageSample {
  double t_s = 0.0;
  double ground_m3 = 0.0;
  double aerial_m3 = 0.0;
  double combined_m3 = 0.0;
  double beyond_aerial_m3 = 0.0;    //!< beyond-barrier volume the aerial robot explored
  double beyond_combined_m3 = 0.0;  //!< beyond-barrier volume either robot explored
};

class CoverageTracker {
 public:
  struct Config {
    std::array<CoverageSensor, kNumEvalRobots> sensor;  //!< ground, aerial
    double min_update_period_s = 1.0;   //!< per robot; closer updates are skipped [s], >= 0
    double trajectory_spacing_m = 0.1;  //!< trajectory points kept this far apart [m], >= 0
    Config();
    void validate() const;
  };

  /// `world` and `grid` must outlive the tracker.
  CoverageTracker(const World& world, const FreeSpaceGrid& grid, const Config& config);

  const Config& config() const { return config_; }
  const FreeSpaceGrid& grid() const { return *grid_; }

  /// One view of robot `r` at base pose T_W_B, sim time t_s. Returns the number of voxels newly
  /// explored by that robot; 0 (and nothing recorded) when skipped: a non-finite pose, time going
  /// backwards, or closer than min_update_period_s to that robot's last update.
  std::size_t update(EvalRobot r, double t_s, const Transform& T_W_B);

  /// The free voxels one view sees through the ray fan (update() with jitter index `k`).
  std::vector<std::int64_t> visibleVoxels(EvalRobot r, const Transform& T_W_B,
                                          std::uint64_t k = 0) const;
  /// Every free voxel whose centre is within range and field of view and in line of sight (one
  /// ray per voxel): the exact set the ray fan approximates (tests, tuning).
  std::vector<std::int64_t> visibleVoxelsBruteForce(EvalRobot r, const Transform& T_W_B) const;

  double exploredM3(EvalRobot r) const {
    return count_[static_cast<int>(r)] * grid_->voxelVolume();
  }
  double combinedM3() const { return combined_ * grid_->voxelVolume(); }
  double beyondExploredM3(EvalRobot r) const {
    return beyond_[static_cast<int>(r)] * grid_->voxelVolume();
  }
  double beyondCombinedM3() const { return beyond_combined_ * grid_->voxelVolume(); }
  /// Voxels of a region beyond the barrier that robot r explored.
  std::size_t regionExplored(EvalRobot r, int region) const;
  bool explored(EvalRobot r, std::int64_t voxel) const;

  const std::vector<CoverageSample>& samples() const { return samples_; }
  const std::vector<Vec3d>& trajectory(EvalRobot r) const {
    return trajectory_[static_cast<int>(r)];
  }
  std::size_t updates(EvalRobot r) const { return updates_[static_cast<int>(r)]; }
  std::size_t skipped() const { return skipped_; }

 private:
  Transform sensorPose(EvalRobot r, const Transform& T_W_B) const;

  const World* world_;
  const FreeSpaceGrid* grid_;
  Config config_;
  std::vector<std::uint8_t> seen_;  //!< bit r: explored by robot r
  std::array<std::size_t, kNumEvalRobots> count_{}, beyond_{}, updates_{};
  std::array<double, kNumEvalRobots> last_t_;
  std::array<std::vector<std::size_t>, kNumEvalRobots> region_count_;
  std::size_t combined_ = 0, beyond_combined_ = 0, skipped_ = 0;
  std::vector<CoverageSample> samples_;
  std::array<std::vector<Vec3d>, kNumEvalRobots> trajectory_;
};

}  // namespace me
