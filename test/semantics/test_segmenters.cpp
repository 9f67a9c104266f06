// OnnxSegmenter on the hand-weighted test network (clear loading errors) and LabelImageSegmenter's
// id → class mapping.
#include "marsupial_explorer/semantics/label_image_segmenter.h"
#include "marsupial_explorer/semantics/onnx_segmenter.h"

#include <gtest/gtest.h>

#include <fstream>

namespace me {
namespace {

const std::string kData = std::string(ME_SOURCE_DIR) + "/test/data/semantics/";

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(OnnxSegmenter, ClassifiesColoursOfTheTestNetwork) {
  OnnxSegmenter seg(OnnxSegmenter::loadConfig(kData + "tiny_segmenter.yaml"));
  EXPECT_EQ(seg.outputChannels(), 4);
  // Four vertical bands: black, blue, red, green (RGB order), at a size other than the input.
  cv::Mat rgb(120, 160, CV_8UC3);
  const cv::Vec3b colours[4] = {{10, 10, 10}, {20, 30, 230}, {220, 40, 30}, {30, 200, 40}};
  for (int r = 0; r < rgb.rows; ++r)
    for (int c = 0; c < rgb.cols; ++c) rgb.at<cv::Vec3b>(r, c) = colours[c / 40];
  const Segmentation s = seg.segment(rgb);
  ASSERT_EQ(s.labels.size(), rgb.size());
  ASSERT_EQ(s.confidence.size(), rgb.size());
  for (int band = 0; band < 4; ++band) {
    const int c = band * 40 + 20;
    EXPECT_EQ(s.labels.at<std::uint8_t>(60, c), band) << "band " << band;
    EXPECT_GT(s.confidence.at<float>(60, c), 0.9f);
    EXPECT_LE(s.confidence.at<float>(60, c), 1.0f);
  }
  EXPECT_THROW(seg.segment(cv::Mat(10, 10, CV_8UC1)), std::invalid_argument);
}

TEST(OnnxSegmenter, MissingModelFileIsNamed) {
  OnnxSegmenter::Config c = OnnxSegmenter::loadConfig(kData + "tiny_segmenter.yaml");
  c.model_path = "/nonexistent/net.onnx";
  const std::string e = errorOf([&] { OnnxSegmenter s(c); });
  EXPECT_NE(e.find("/nonexistent/net.onnx"), std::string::npos) << e;
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;
}

TEST(OnnxSegmenter, WrongOutputChannelsNameBothFiles) {
  const std::string e = errorOf(
      [&] { OnnxSegmenter s(OnnxSegmenter::loadConfig(kData + "tiny_segmenter_3ch.yaml")); });
  EXPECT_NE(e.find("tiny_segmenter.onnx' outputs 4 channels"), std::string::npos) << e;
  EXPECT_NE(e.find("tiny_segmenter_3ch.yaml maps 3"), std::string::npos) << e;
}

TEST(OnnxSegmenter, CorruptModelIsNamed) {
  const std::string bad = ::testing::TempDir() + "/corrupt.onnx";
  std::ofstream(bad) << "this is not a protobuf";
  OnnxSegmenter::Config c = OnnxSegmenter::loadConfig(kData + "tiny_segmenter.yaml");
  c.model_path = bad;
  std::string e = errorOf([&] { OnnxSegmenter s(c); });
  EXPECT_NE(e.find("corrupt.onnx"), std::string::npos) << e;
  EXPECT_NE(e.find("cannot load"), std::string::npos) << e;
}

TEST(OnnxSegmenter, ConfigErrorsNameTheFileAndKey) {
  const std::string path = ::testing::TempDir() + "/seg_bad.yaml";
  std::ofstream(path) << "model: x.onnx\ninput_width: 64\nmean: [0, 0, 0]\nstd: [1, 1, 1]\n"
                         "channel_classes: [optimal]\n";
  std::string e = errorOf([&] { OnnxSegmenter::loadConfig(path); });
  EXPECT_NE(e.find("seg_bad.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("input_height"), std::string::npos) << e;
  std::ofstream(path) << "model: x.onnx\ninput_width: 64\ninput_height: 48\nmean: [0, 0]\n"
                         "std: [1, 1, 1]\nchannel_classes: [optimal]\n";
  e = errorOf([&] { OnnxSegmenter::loadConfig(path); });
  EXPECT_NE(e.find("'mean' needs 3 values"), std::string::npos) << e;
  std::ofstream(path) << "model: x.onnx\ninput_width: 64\ninput_height: 48\nmean: [0, 0, 0]\n"
                         "std: [1, 1, 1]\nchannel_classes: [optimal, lava]\n";
  e = errorOf([&] { OnnxSegmenter::loadConfig(path); });
  EXPECT_NE(e.find("lava"), std::string::npos) << e;
  std::ofstream(path) << "model: x.onnx\ninput_widht: 64\n";
  e = errorOf([&] { OnnxSegmenter::loadConfig(path); });
  EXPECT_NE(e.find("unknown key 'input_widht'"), std::string::npos) << e;
}

TEST(LabelImageSegmenter, MapsMono8AndMono16Ids) {
  LabelImageSegmenter seg(LabelImageSegmenter::loadConfig(kData + "label_map_test.yaml"));
  cv::Mat ids16(1, 8, CV_16UC1);
  const std::uint16_t in[8] = {1, 300, 6, 31, 33, 10, 20, 7};
  for (int i = 0; i < 8; ++i) ids16.at<std::uint16_t>(0, i) = in[i];
  const std::uint8_t expected[8] = {0, 0, 1, 1, 1, 2, 3, kNoTerrainClass};
  Segmentation s = seg.segment(ids16);
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(s.labels.at<std::uint8_t>(0, i), expected[i]) << "id " << in[i];
    EXPECT_FLOAT_EQ(s.confidence.at<float>(0, i), expected[i] == kNoTerrainClass ? 0.f : 1.f);
  }
  cv::Mat ids8(1, 3, CV_8UC1);
  ids8.at<std::uint8_t>(0, 0) = 33;
  ids8.at<std::uint8_t>(0, 1) = 11;
  ids8.at<std::uint8_t>(0, 2) = 99;
  s = seg.segment(ids8);
  EXPECT_EQ(s.labels.at<std::uint8_t>(0, 0), 1);
  EXPECT_EQ(s.labels.at<std::uint8_t>(0, 1), 2);
  EXPECT_EQ(s.labels.at<std::uint8_t>(0, 2), kNoTerrainClass);
  EXPECT_THROW(seg.segment(cv::Mat(2, 2, CV_32FC1)), std::invalid_argument);
}

TEST(LabelImageSegmenter, ShippedLabelMapLoads) {
  const auto c =
      LabelImageSegmenter::loadConfig(std::string(ME_SOURCE_DIR) + "/config/ground/label_map.yaml");
  EXPECT_EQ(c.ids.size(), 4u);
}

TEST(LabelImageSegmenter, BadMapsAreNamed) {
  const std::string path = ::testing::TempDir() + "/map_bad.yaml";
  std::ofstream(path) << "rough: [1, 2]\noptimal: [2]\n";
  std::string e = errorOf([&] { LabelImageSegmenter::loadConfig(path); });
  EXPECT_NE(e.find("map_bad.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("id 2"), std::string::npos) << e;
  std::ofstream(path) << "swamp: [1]\n";
  e = errorOf([&] { LabelImageSegmenter::loadConfig(path); });
  EXPECT_NE(e.find("unknown class 'swamp'"), std::string::npos) << e;
  std::ofstream(path) << "rough: [70000]\n";
  e = errorOf([&] { LabelImageSegmenter::loadConfig(path); });
  EXPECT_NE(e.find("70000"), std::string::npos) << e;
}

}  // namespace
}  // namespace me
