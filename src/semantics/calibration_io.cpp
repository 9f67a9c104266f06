#include "marsupial_explorer/semantics/calibration_io.h"

#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/common/transform.h"

#include <yaml-cpp/yaml.h>

#include <stdexcept>

namespace me {

namespace {

YAML::Node loadYaml(const std::string& path, const char* what) {
  try {
    const YAML::Node root = YAML::LoadFile(path);
    if (!root.IsMap())
      throw std::runtime_error(std::string(what) + " '" + path + "': not a mapping");
    return root;
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(std::string(what) + " '" + path + "': cannot read: " + e.what());
  }
}

std::vector<double> readNumbers(const YAML::Node& node, const std::string& key,
                                const std::string& path, const char* what) {
  try {
    return node.as<std::vector<double>>();
  } catch (const YAML::Exception&) {
    throw std::runtime_error(std::string(what) + " '" + path + "': '" + key +
                             "' must be a list of numbers");
  }
}

/// camera_calibration writes matrices as {rows, cols, data}; accept a bare list too.
std::vector<double> readMatrix(const YAML::Node& root, const std::string& key,
                               const std::string& path, std::size_t expected) {
  const YAML::Node node = root[key];
  if (!node) throw std::runtime_error("camera info '" + path + "': missing '" + key + "'");
  const YAML::Node data = node.IsMap() ? node["data"] : node;
  if (!data) throw std::runtime_error("camera info '" + path + "': '" + key + "' has no 'data'");
  auto v = readNumbers(data, key, path, "camera info");
  if (expected && v.size() != expected) {
    throw std::runtime_error("camera info '" + path + "': '" + key + "' has " +
                             std::to_string(v.size()) + " values, expected " +
                             std::to_string(expected));
  }
  return v;
}

}  // namespace

CameraModel::Config loadCameraInfoYaml(const std::string& path) {
  const YAML::Node root = loadYaml(path, "camera info");
  CameraModel::Config c;
  for (const char* key : {"image_width", "image_height"}) {
    if (!root[key]) throw std::runtime_error("camera info '" + path + "': missing '" + key + "'");
  }
  try {
    c.width = root["image_width"].as<int>();
    c.height = root["image_height"].as<int>();
  } catch (const YAML::Exception&) {
    throw std::runtime_error("camera info '" + path + "': image size must be integers");
  }
  const auto K = readMatrix(root, "camera_matrix", path, 9);
  c.fx = K[0];
  c.cx = K[2];
  c.fy = K[4];
  c.cy = K[5];
  if (root["distortion_coefficients"]) {
    c.distortion = readMatrix(root, "distortion_coefficients", path, 0);
  }
  c.distortion_model = root["distortion_model"] ? root["distortion_model"].as<std::string>()
                                                : (c.distortion.empty() ? "" : "plumb_bob");
  try {
    c.validate();
  } catch (const ConfigError& e) {
    throw std::runtime_error("camera info '" + path + "': " + e.what());
  }
  return c;
}

Transform loadExtrinsicsYaml(const std::string& path) {
  const YAML::Node root = loadYaml(path, "extrinsics");
  Transform T = Transform::Identity();
  if (root["T_camera_lidar"]) {
    const auto v = readNumbers(root["T_camera_lidar"], "T_camera_lidar", path, "extrinsics");
    if (v.size() != 16) {
      throw std::runtime_error("extrinsics '" + path + "': 'T_camera_lidar' has " +
                               std::to_string(v.size()) + " numbers, expected 16 (row-major 4x4)");
    }
    Eigen::Matrix4d M;
    for (int i = 0; i < 16; ++i) M(i / 4, i % 4) = v[i];
    if ((M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9) {
      throw std::runtime_error("extrinsics '" + path +
                               "': last row of T_camera_lidar must be 0 0 0 1");
    }
    T.matrix() = M;
  } else if (root["translation"] && root["rotation"]) {
    const auto t = readNumbers(root["translation"], "translation", path, "extrinsics");
    const auto q = readNumbers(root["rotation"], "rotation", path, "extrinsics");
    if (t.size() != 3 || q.size() != 4) {
      throw std::runtime_error("extrinsics '" + path +
                               "': 'translation' needs 3 numbers and 'rotation' 4 (x, y, z, w)");
    }
    try {
      T = makeTransform(Vec3d(t[0], t[1], t[2]), Quatd(q[3], q[0], q[1], q[2]));
    } catch (const std::exception& e) {
      throw std::runtime_error("extrinsics '" + path + "': " + e.what());
    }
  } else {
    throw std::runtime_error("extrinsics '" + path +
                             "': expected 'T_camera_lidar' (16 numbers) or 'translation' + "
                             "'rotation' (quaternion x, y, z, w)");
  }
  if (!isValidTransform(T, 1e-4)) {
    throw std::runtime_error("extrinsics '" + path + "': the rotation is not orthonormal");
  }
  return T;
}

}  // namespace me
