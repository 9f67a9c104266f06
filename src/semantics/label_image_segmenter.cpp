#include "marsupial_explorer/semantics/label_image_segmenter.h"

#include "marsupial_explorer/common/config_check.h"

#include <yaml-cpp/yaml.h>

#include <stdexcept>

namespace me {

void LabelImageSegmenter::Config::validate() const {
  std::map<int, TerrainClass> seen;
  for (const auto& [cls, list] : ids) {
    for (int id : list) {
      checkInRange(id, 0, 65535, std::string(terrainClassName(cls)) + " id");
      const auto it = seen.find(id);
      if (it != seen.end() && it->second != cls) {
        throw ConfigError(source, "lists id " + std::to_string(id) + " under both '" +
                                      terrainClassName(it->second) + "' and '" +
                                      terrainClassName(cls) + "'");
      }
      seen.emplace(id, cls);
    }
  }
}

LabelImageSegmenter::Config LabelImageSegmenter::loadConfig(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("label map '" + path + "': cannot read: " + e.what());
  }
  if (!root.IsMap()) throw std::runtime_error("label map '" + path + "': expected a mapping");
  Config c;
  c.source = path;
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    const auto cls = terrainClassFromName(key);
    if (!cls) {
      throw std::runtime_error("label map '" + path + "': unknown class '" + key +
                               "' (expected untraversable, undesirable, rough, optimal)");
    }
    if (!kv.second.IsSequence()) {
      throw std::runtime_error("label map '" + path + "': '" + key + "' must be a list of ids");
    }
    try {
      for (const auto& id : kv.second) c.ids[*cls].push_back(id.as<int>());
    } catch (const YAML::Exception&) {
      throw std::runtime_error("label map '" + path + "': '" + key + "' has a non-integer id");
    }
  }
  try {
    c.validate();
  } catch (const ConfigError& e) {
    throw std::runtime_error("label map '" + path + "': " + e.what());
  }
  return c;
}

LabelImageSegmenter::LabelImageSegmenter(const Config& config)
    : config_(config), lut_(65536, kNoTerrainClass) {
  config_.validate();
  for (const auto& [cls, list] : config_.ids) {
    for (int id : list) lut_[id] = static_cast<std::uint8_t>(cls);
  }
}

Segmentation LabelImageSegmenter::segment(const cv::Mat& ids) {
  Segmentation out;
  out.labels.create(ids.size(), CV_8UC1);
  if (ids.type() == CV_8UC1) {
    for (int r = 0; r < ids.rows; ++r) {
      const auto* in = ids.ptr<std::uint8_t>(r);
      auto* o = out.labels.ptr<std::uint8_t>(r);
      for (int c = 0; c < ids.cols; ++c) o[c] = lut_[in[c]];
    }
  } else if (ids.type() == CV_16UC1) {
    for (int r = 0; r < ids.rows; ++r) {
      const auto* in = ids.ptr<std::uint16_t>(r);
      auto* o = out.labels.ptr<std::uint8_t>(r);
      for (int c = 0; c < ids.cols; ++c) o[c] = lut_[in[c]];
    }
  } else {
    throw std::invalid_argument("LabelImageSegmenter: label image must be mono8 or mono16");
  }
  out.confidence = cv::Mat(ids.size(), CV_32FC1, cv::Scalar(1.0f));
  out.confidence.setTo(0.0f, out.labels == kNoTerrainClass);
  return out;
}

}  // namespace me
