// An RGB-D camera (default RealSense D435-like) rendered by ray casting a World: colour from the
// per-material appearance (albedo, world-fixed texture noise, a headlight falloff), depth aligned
// to colour in millimetres with noise growing with z², the true intrinsics, and a per-pixel
// ground-truth class image. Immutable after construction; render() is thread-safe.
#pragma once

#include "marsupial_explorer/common/terrain_class.h"
#include "marsupial_explorer/common/types.h"
#include "marsupial_explorer/sim/world.h"

#include <cstdint>
#include <vector>

namespace me {

/// Pinhole intrinsics without distortion, ROS convention (integer pixel coordinates are centres).
struct CameraIntrinsics {
  int width = 0, height = 0;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;  //!< [px]
};

/// One frame, row-major, in the camera optical frame (z forward, x right, y down).
struct RgbdFrame {
  CameraIntrinsics K;
  std::vector<std::uint8_t> rgb;        //!< 3 · width · height, rgb8
  std::vector<std::uint16_t> depth_mm;  //!< width · height, 0 = no depth
  std::vector<std::uint8_t> labels;     //!< TerrainClass per pixel, kNoTerrainClass = no surface
};

class RgbdModel {
 public:
  struct Config {
    int width = 640;                   //!< [px], >= 1
    int height = 480;                  //!< [px], >= 1
    double horizontal_fov_deg = 69.0;  //!< (0, 170)
    double vertical_fov_deg = 42.0;    //!< (0, 170)
    double min_depth_m = 0.2;          //!< [m], >= 0
    double max_depth_m = 8.0;          //!< [m], > min_depth_m
    double depth_noise_per_m = 0.001;  //!< sigma_z = depth_noise_per_m · z² [1/m], >= 0
    double color_range_m = 8.0;        //!< colour is rendered up to here, black beyond [m]
    double headlight_range_m = 4.0;    //!< light falls off as 1 / (1 + (d / this)²) [m], > 0
    double ambient = 0.03;             //!< ambient light in [0, 1]
    double exposure = 1.6;             //!< brightness gain, > 0
    double pixel_noise = 0.015;        //!< amplitude of the uniform per-pixel noise, [0, 1]
    void validate() const;
  };

  RgbdModel() : RgbdModel(Config()) {}
  explicit RgbdModel(const Config& config);
  const Config& config() const { return config_; }
  /// fx = (width / 2) / tan(hfov / 2), fy likewise; cx = (width - 1) / 2, cy = (height - 1) / 2.
  const CameraIntrinsics& intrinsics() const { return K_; }

  /// Renders from the optical-frame pose T_W_C. The same seed gives the same frame.
  RgbdFrame render(const World& world, const Transform& T_W_C, std::uint64_t seed) const;

  /// World-fixed texture in [1 - a, 1 + a] for a material at a point (value noise).
  static double texture(const Vec3d& p_W, double scale_m, double amplitude);

 private:
  Config config_;
  CameraIntrinsics K_;
  std::vector<Vec3d> rays_C_;  //!< unit ray per pixel, optical frame
};

}  // namespace me
