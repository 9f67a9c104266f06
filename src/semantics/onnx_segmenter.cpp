#include "marsupial_explorer/semantics/onnx_segmenter.h"

#include "marsupial_explorer/common/config_check.h"

#include <yaml-cpp/yaml.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <fstream>
#include <set>
#include <stdexcept>

namespace me {

namespace {

std::uint8_t labelOf(const std::string& name) {
  if (name == "none") return kNoTerrainClass;
  const auto c = terrainClassFromName(name);
  if (!c) throw ConfigError("channel_classes", "has unknown class '" + name + "'");
  return static_cast<std::uint8_t>(*c);
}

std::string folderOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

template <typename T>
T readKey(const YAML::Node& root, const std::string& key, const std::string& path) {
  if (!root[key])
    throw std::runtime_error("segmenter config '" + path + "': missing '" + key + "'");
  try {
    return root[key].as<T>();
  } catch (const YAML::Exception&) {
    throw std::runtime_error("segmenter config '" + path + "': '" + key + "' has the wrong type");
  }
}

std::array<double, 3> readTriple(const YAML::Node& root, const std::string& key,
                                 const std::string& path) {
  const auto v = readKey<std::vector<double>>(root, key, path);
  if (v.size() != 3) {
    throw std::runtime_error("segmenter config '" + path + "': '" + key + "' needs 3 values, has " +
                             std::to_string(v.size()));
  }
  return {v[0], v[1], v[2]};
}

}  // namespace

void OnnxSegmenter::Config::validate() const {
  checkNotEmpty(model_path, "model_path");
  check(input_width, GT, 0, "input_width");
  check(input_height, GT, 0, "input_height");
  for (int i = 0; i < 3; ++i) {
    check(mean[i], GE, -1e6, "mean");
    check(std[i], GT, 0.0, "std");
  }
  if (channel_classes.empty()) throw ConfigError("channel_classes", "must not be empty");
  for (const auto& name : channel_classes) labelOf(name);
}

OnnxSegmenter::Config OnnxSegmenter::loadConfig(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("segmenter config '" + path + "': cannot read: " + e.what());
  }
  if (!root.IsMap()) throw std::runtime_error("segmenter config '" + path + "': not a mapping");
  static const std::set<std::string> known = {"model", "input_width",     "input_height", "mean",
                                              "std",   "channel_classes", "bgr_input",    "output"};
  for (const auto& kv : root) {
    const auto key = kv.first.as<std::string>();
    if (!known.count(key)) {
      throw std::runtime_error("segmenter config '" + path + "': unknown key '" + key + "'");
    }
  }
  Config c;
  c.source = path;
  const auto model = readKey<std::string>(root, "model", path);
  c.model_path = (!model.empty() && model[0] == '/') ? model : folderOf(path) + "/" + model;
  c.input_width = readKey<int>(root, "input_width", path);
  c.input_height = readKey<int>(root, "input_height", path);
  c.mean = readTriple(root, "mean", path);
  c.std = readTriple(root, "std", path);
  c.channel_classes = readKey<std::vector<std::string>>(root, "channel_classes", path);
  if (root["bgr_input"]) c.bgr_input = readKey<bool>(root, "bgr_input", path);
  if (root["output"]) {
    const auto out = readKey<std::string>(root, "output", path);
    if (out != "logits" && out != "probability") {
      throw std::runtime_error("segmenter config '" + path + "': 'output' is '" + out +
                               "', expected logits or probability");
    }
    c.output_is_probability = out == "probability";
  }
  try {
    c.validate();
  } catch (const ConfigError& e) {
    throw std::runtime_error("segmenter config '" + path + "': " + e.what());
  }
  return c;
}

OnnxSegmenter::OnnxSegmenter(const Config& config) : config_(config) {
  config_.validate();
  for (const auto& name : config_.channel_classes) channel_label_.push_back(labelOf(name));
  const std::string& file = config_.model_path;
  if (!std::ifstream(file).good()) {
    throw std::runtime_error("ONNX model '" + file + "' (from " + config_.source +
                             ") does not exist or cannot be read");
  }
  try {
    net_ = cv::dnn::readNetFromONNX(file);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("ONNX model '" + file + "': OpenCV DNN cannot load it: " + e.what());
  }
  if (net_.empty()) throw std::runtime_error("ONNX model '" + file + "': empty network");
  net_.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net_.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  // One pass on a blank image checks the input size and the output shape.
  cv::Mat scores;
  try {
    net_.setInput(makeBlob(
        cv::Mat(config_.input_height, config_.input_width, CV_8UC3, cv::Scalar::all(128))));
    scores = net_.forward();
  } catch (const cv::Exception& e) {
    throw std::runtime_error("ONNX model '" + file + "' fails on a " +
                             std::to_string(config_.input_width) + "x" +
                             std::to_string(config_.input_height) + " RGB input (input size of " +
                             config_.source + "): " + e.what());
  }
  if (scores.dims != 4 || scores.size[0] != 1) {
    throw std::runtime_error("ONNX model '" + file + "' outputs a " + std::to_string(scores.dims) +
                             "-D tensor; expected [1, channels, height, width]");
  }
  if (scores.size[1] != outputChannels()) {
    throw std::runtime_error("ONNX model '" + file + "' outputs " + std::to_string(scores.size[1]) +
                             " channels but " + config_.source + " maps " +
                             std::to_string(outputChannels()) + " (channel_classes)");
  }
}

cv::Mat OnnxSegmenter::makeBlob(const cv::Mat& rgb) const {
  cv::Mat resized, f;
  const cv::Size in(config_.input_width, config_.input_height);
  if (rgb.size() == in) {
    resized = rgb;
  } else {
    cv::resize(rgb, resized, in, 0, 0, cv::INTER_AREA);
  }
  resized.convertTo(f, CV_32FC3, 1.0 / 255.0);
  int order[3] = {0, 1, 2};
  if (config_.bgr_input) std::swap(order[0], order[2]);
  const cv::Scalar mean(config_.mean[order[0]], config_.mean[order[1]], config_.mean[order[2]]);
  const cv::Scalar stdv(config_.std[order[0]], config_.std[order[1]], config_.std[order[2]]);
  cv::subtract(f, mean, f);
  cv::divide(f, stdv, f);
  return cv::dnn::blobFromImage(f, 1.0, cv::Size(), cv::Scalar(), config_.bgr_input, false, CV_32F);
}

void OnnxSegmenter::decode(const cv::Mat& scores, const cv::Size& size, Segmentation* out) const {
  const int C = scores.size[1], h = scores.size[2], w = scores.size[3];
  cv::Mat labels(h, w, CV_8UC1), conf(h, w, CV_32FC1);
  const float* s = scores.ptr<float>();
  const std::size_t plane = static_cast<std::size_t>(h) * w;
  for (std::size_t i = 0; i < plane; ++i) {
    int best = 0;
    float best_v = s[i];
    for (int c = 1; c < C; ++c) {
      const float v = s[c * plane + i];
      if (v > best_v) best_v = v, best = c;
    }
    float p = best_v;
    if (!config_.output_is_probability) {  // softmax probability of the winner
      double sum = 0.0;
      for (int c = 0; c < C; ++c) sum += std::exp(double(s[c * plane + i] - best_v));
      p = static_cast<float>(1.0 / sum);
    }
    labels.ptr<std::uint8_t>()[i] = channel_label_[best];
    conf.ptr<float>()[i] = p;
  }
  if (labels.size() == size) {
    out->labels = labels;
    out->confidence = conf;
  } else {
    cv::resize(labels, out->labels, size, 0, 0, cv::INTER_NEAREST);
    cv::resize(conf, out->confidence, size, 0, 0, cv::INTER_LINEAR);
  }
}

Segmentation OnnxSegmenter::segment(const cv::Mat& rgb) {
  if (rgb.type() != CV_8UC3 || rgb.empty()) {
    throw std::invalid_argument("OnnxSegmenter: expected a non-empty rgb8 (CV_8UC3) image");
  }
  net_.setInput(makeBlob(rgb));
  const cv::Mat scores = net_.forward();
  Segmentation out;
  decode(scores, rgb.size(), &out);
  return out;
}

}  // namespace me
