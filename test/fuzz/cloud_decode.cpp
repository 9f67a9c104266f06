// libFuzzer harness of the one PointCloud2 decoder (ros/cloud_decode.h). The input describes a
// message field by field (fuzz_util.h Reader, little-endian; missing bytes read as 0):
//   u32 height, u32 width, u32 point_step, u32 row_step, u8 is_bigendian, u8 flags,
//   u8 field count (at most 8), per field: u8 name length, name, u32 offset, u8 datatype,
//   u32 count; the rest is `data`.
// flags bit 0: "traversability" is a required extra field. The decoder must refuse or decode
// without a sanitizer error, and a decoded cloud must account for every point.
#include "marsupial_explorer/ros/cloud_decode.h"
#include "fuzz_util.h"

#include <cmath>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  me_fuzz::Reader in(data, size);
  sensor_msgs::PointCloud2 msg;
  msg.header.frame_id = "lidar";
  msg.height = in.get<std::uint32_t>();
  msg.width = in.get<std::uint32_t>();
  msg.point_step = in.get<std::uint32_t>();
  msg.row_step = in.get<std::uint32_t>();
  msg.is_bigendian = in.get<std::uint8_t>() & 1;
  const std::uint8_t flags = in.get<std::uint8_t>();
  const int fields = in.get<std::uint8_t>() % 9;
  for (int i = 0; i < fields; ++i) {
    sensor_msgs::PointField f;
    f.name = in.bytes(in.get<std::uint8_t>() % 32);
    f.offset = in.get<std::uint32_t>();
    f.datatype = in.get<std::uint8_t>();
    f.count = in.get<std::uint32_t>();
    msg.fields.push_back(f);
  }
  msg.data.assign(in.rest(), in.rest() + in.remaining());

  const std::vector<me::CloudField> extra = {{"intensity", false},
                                             {"traversability", (flags & 1) != 0}};
  const me::DecodedCloud c = me::decodeCloud(msg, extra);
  if (!c.ok()) {
    ME_FUZZ_CHECK(c.points.empty() && c.nonfinite == 0);
    return 0;
  }
  const std::uint64_t n = static_cast<std::uint64_t>(msg.width) * msg.height;
  ME_FUZZ_CHECK(c.points.size() + c.nonfinite == n);
  ME_FUZZ_CHECK(c.rows == msg.height && c.cols == msg.width);
  ME_FUZZ_CHECK(c.extra.size() == extra.size());
  for (const auto& values : c.extra) {
    ME_FUZZ_CHECK(values.empty() || values.size() == c.points.size());
  }
  if (flags & 1) ME_FUZZ_CHECK(c.extra[1].size() == c.points.size());
  for (const me::Vec3f& p : c.points) ME_FUZZ_CHECK(p.allFinite());
  return 0;
}
