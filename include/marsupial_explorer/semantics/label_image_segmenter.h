// TerrainSegmenter backend for users who run their own network: a label image of ids (mono8 or
// mono16) and a map from class name to ids (`undesirable: [6, 31, 33]`). Unmapped ids → none.
// Confidence is 1 where mapped. Immutable after construction, thread-safe.
#pragma once

#include "marsupial_explorer/semantics/terrain_segmenter.h"

#include <map>
#include <string>
#include <vector>

namespace me {

class LabelImageSegmenter : public TerrainSegmenter {
 public:
  struct Config {
    std::map<TerrainClass, std::vector<int>> ids;  //!< ids of each class, each in [0, 65535]
    std::string source = "(inline)";               //!< where the map came from, for errors
    void validate() const;                         //!< an id listed twice is an error
  };

  /// Reads a label map YAML: keys are class names, values lists of ids. Throws std::runtime_error
  /// naming the file and the offending key or id.
  static Config loadConfig(const std::string& yaml_path);

  explicit LabelImageSegmenter(const Config& config);
  std::string expectedInput() const override { return "mono8/mono16"; }
  /// CV_8UC1 or CV_16UC1 ids → labels; throws std::invalid_argument on another type.
  Segmentation segment(const cv::Mat& ids) override;

 private:
  Config config_;
  std::vector<std::uint8_t> lut_;  //!< id → label value, 65536 entries
};

}  // namespace me
