// libFuzzer harness of the image decoding of semantic_fusion_node (ros/semantic_conversions.h)
// and what the node does with a decoded image set: camera_info → CameraModel, label ids (or
// colour) and depth → cv::Mat, the label image segmenter and SemanticFusion::makeFrame (normals
// from depth, T^s per pixel, paper eq. 2). The input (fuzz_util.h Reader, little-endian):
//   u8 flags (bit 0: colour instead of label ids), two images (labels or colour, then depth),
//   each u32 height, u32 width, u32 step, u8 is_bigendian, u8 encoding index, u16 data length,
//   data; then camera_info: u32 width, u32 height, f64 fx, fy, cx, cy, u8 D count (at most 8),
//   D as f64, u8 distortion model index.
// Every failure must be a std::exception (the node drops the set and counts it); a decoded set
// must give images of the message's size and T^s in [0, 1] or NaN.
#include "fuzz_util.h"
#include "marsupial_explorer/ros/semantic_conversions.h"
#include "marsupial_explorer/semantics/label_image_segmenter.h"
#include "marsupial_explorer/semantics/semantic_fusion.h"

#include <cmath>
#include <stdexcept>

namespace {

const char* const kEncodings[] = {"mono8", "8UC1",  "mono16", "16UC1", "32FC1", "rgb8",
                                  "bgr8",  "rgba8", "bgra8",  "8UC3",  "",      "64FC1"};
const char* const kModels[] = {"plumb_bob", "rational_polynomial", "", "equidistant"};

sensor_msgs::Image readImage(me_fuzz::Reader& in) {
  sensor_msgs::Image m;
  m.header.frame_id = "camera";
  m.height = in.get<std::uint32_t>();
  m.width = in.get<std::uint32_t>();
  m.step = in.get<std::uint32_t>();
  m.is_bigendian = in.get<std::uint8_t>() & 1;
  m.encoding = kEncodings[in.get<std::uint8_t>() % (sizeof(kEncodings) / sizeof(kEncodings[0]))];
  const std::string data = in.bytes(in.get<std::uint16_t>());
  m.data.assign(data.begin(), data.end());
  return m;
}

me::LabelImageSegmenter::Config labelMap() {
  me::LabelImageSegmenter::Config c;  // config/ground/label_map.yaml
  c.ids[me::TerrainClass::kUntraversable] = {0};
  c.ids[me::TerrainClass::kUndesirable] = {1};
  c.ids[me::TerrainClass::kRough] = {2};
  c.ids[me::TerrainClass::kOptimal] = {3};
  return c;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static me::LabelImageSegmenter segmenter(labelMap());
  static me::SemanticFusion fusion{me::SemanticFusion::Config{}};
  me_fuzz::Reader in(data, size);
  const bool colour = in.get<std::uint8_t>() & 1;
  const sensor_msgs::Image image = readImage(in);
  const sensor_msgs::Image depth = readImage(in);
  sensor_msgs::CameraInfo info;
  info.width = in.get<std::uint32_t>();
  info.height = in.get<std::uint32_t>();
  info.K[0] = in.get<double>();
  info.K[4] = in.get<double>();
  info.K[2] = in.get<double>();
  info.K[5] = in.get<double>();
  info.K[8] = 1.0;
  info.D.resize(in.get<std::uint8_t>() % 9);
  for (double& d : info.D) d = in.get<double>();
  info.distortion_model = kModels[in.get<std::uint8_t>() % 4];

  try {
    // The order of SemanticFusionNode::imageCallback.
    const me::CameraModel camera(me::cameraConfigFromMsg(info));
    if (image.width != info.width || image.height != info.height || depth.width != image.width ||
        depth.height != image.height) {
      return 0;  // refused by the node's size checks
    }
    const cv::Mat input = colour ? me::rgbFromMsg(image) : me::labelIdsFromMsg(image);
    const cv::Mat depth_m = me::depthFromMsg(depth, 0.001);
    ME_FUZZ_CHECK(input.rows == static_cast<int>(image.height));
    ME_FUZZ_CHECK(input.cols == static_cast<int>(image.width));
    ME_FUZZ_CHECK(depth_m.rows == input.rows && depth_m.cols == input.cols);
    ME_FUZZ_CHECK(depth_m.type() == CV_32FC1);
    if (colour) return 0;  // colour goes to the ONNX network, not fuzzed here
    const me::Segmentation seg = segmenter.segment(input);
    const me::SemanticFrame frame = fusion.makeFrame(seg, depth_m, camera, me::Vec3d(0, -1, 0));
    ME_FUZZ_CHECK(frame.traversability.rows == input.rows);
    ME_FUZZ_CHECK(frame.traversability.cols == input.cols);
    for (int r = 0; r < frame.traversability.rows; ++r) {
      for (int c = 0; c < frame.traversability.cols; ++c) {
        const float t = frame.traversability.at<float>(r, c);
        ME_FUZZ_CHECK(std::isnan(t) || (t >= 0.f && t <= 1.f));
      }
    }
  } catch (const std::exception&) {
  }
  return 0;
}
