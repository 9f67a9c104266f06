// Reading calibration files of the offline tools: the ROS camera_calibration YAML layout
// (image_width, image_height, camera_matrix, distortion_model, distortion_coefficients) and an
// extrinsics YAML (`T_camera_lidar:` 16 row-major numbers, or `translation` + `rotation`
// quaternion x, y, z, w). Errors name the file and the key. Pure functions, thread-safe.
#pragma once

#include "marsupial_explorer/common/types.h"
#include "marsupial_explorer/semantics/camera_model.h"

#include <string>

namespace me {

/// Throws std::runtime_error naming the file and the missing or malformed key.
CameraModel::Config loadCameraInfoYaml(const std::string& path);

/// T_C_L (LiDAR → camera optical frame). Throws std::runtime_error on a bad file or a matrix that
/// is not a rigid transform.
Transform loadExtrinsicsYaml(const std::string& path);

}  // namespace me
