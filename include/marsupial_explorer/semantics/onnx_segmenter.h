// TerrainSegmenter backend that runs any ONNX segmentation network with OpenCV DNN: RGB in,
// [1, C, h, w] scores out; each output channel maps to a terrain class (or to none). The model
// and its description come from a YAML file (see docs/semantic_fusion_node.md). Not thread-safe
// (one cv::dnn::Net); use one instance per thread.
#pragma once

#include "marsupial_explorer/semantics/terrain_segmenter.h"

#include <opencv2/dnn.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace me {

class OnnxSegmenter : public TerrainSegmenter {
 public:
  struct Config {
    std::string model_path;                       //!< the .onnx file
    int input_width = 0;                          //!< network input width [px], > 0
    int input_height = 0;                         //!< network input height [px], > 0
    std::array<double, 3> mean{{0.0, 0.0, 0.0}};  //!< per channel, on values scaled to [0, 1]
    std::array<double, 3> std{{1.0, 1.0, 1.0}};   //!< per channel, > 0
    bool bgr_input = false;                       //!< feed B G R instead of R G B
    bool output_is_probability = false;           //!< false: logits (softmax applied here)
    std::vector<std::string> channel_classes;     //!< class name or "none" per output channel
    std::string source = "(inline)";              //!< where the config came from, for errors
    void validate() const;
  };

  /// Reads a segmenter YAML (`model`, `input_width`, `input_height`, `mean`, `std`,
  /// `channel_classes`, optional `bgr_input`, `output`); `model` is relative to the YAML's folder.
  /// Throws std::runtime_error naming the file and the key on any problem.
  static Config loadConfig(const std::string& yaml_path);

  /// Loads the network and checks its output shape by one forward pass on a blank image; throws
  /// std::runtime_error naming the model file and the mismatch.
  explicit OnnxSegmenter(const Config& config);

  std::string expectedInput() const override { return "rgb8"; }
  Segmentation segment(const cv::Mat& rgb) override;
  const Config& config() const { return config_; }
  int outputChannels() const { return static_cast<int>(config_.channel_classes.size()); }

 private:
  cv::Mat makeBlob(const cv::Mat& rgb) const;
  void decode(const cv::Mat& scores, const cv::Size& size, Segmentation* out) const;

  Config config_;
  cv::dnn::Net net_;
  std::vector<std::uint8_t> channel_label_;  //!< output channel → label value
};

}  // namespace me
