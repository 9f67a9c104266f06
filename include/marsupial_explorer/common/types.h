// Shared value types of the core libraries: Eigen aliases, typed IDs, time stamps. Thread-safe
// (values).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <functional>
#include <limits>
#include <ostream>
#include <string>

namespace me {

using Vec2d = Eigen::Vector2d;
using Vec3d = Eigen::Vector3d;
using Vec2f = Eigen::Vector2f;
using Vec3f = Eigen::Vector3f;
using Vec2i = Eigen::Vector2i;
using Vec3i = Eigen::Vector3i;
using Mat3d = Eigen::Matrix3d;
using Quatd = Eigen::Quaterniond;
//! A rigid transform. Named T_A_B: maps points in frame B into frame A (p_A = T_A_B * p_B).
using Transform = Eigen::Isometry3d;

//! Time since the epoch [ns]. 0 means "not stamped".
using StampNs = std::uint64_t;

//! The value of a layer or field that is not known yet.
constexpr float kUnknownF = std::numeric_limits<float>::quiet_NaN();

/// A 64-bit identifier that cannot be mixed up with another kind of identifier.
template <typename Tag>
class TypedId {
 public:
  constexpr TypedId() = default;
  constexpr explicit TypedId(std::uint64_t value) : value_(value) {}
  constexpr std::uint64_t value() const { return value_; }
  constexpr bool operator==(const TypedId& o) const { return value_ == o.value_; }
  constexpr bool operator!=(const TypedId& o) const { return value_ != o.value_; }
  constexpr bool operator<(const TypedId& o) const { return value_ < o.value_; }

 private:
  std::uint64_t value_ = 0;
};

template <typename Tag>
std::ostream& operator<<(std::ostream& os, const TypedId<Tag>& id) {
  return os << id.value();
}

struct NodeIdTag {};
struct ZoneIdTag {};
struct HandoffIdTag {};
using NodeId = TypedId<NodeIdTag>;        //!< a navigation-graph vertex
using ZoneId = TypedId<ZoneIdTag>;        //!< a deployment zone
using HandoffId = TypedId<HandoffIdTag>;  //!< one ground-to-aerial handoff

/// Frame and time of a piece of data, the core twin of std_msgs/Header.
struct Header {
  std::string frame_id;
  StampNs stamp_ns = 0;
  bool operator==(const Header& o) const {
    return frame_id == o.frame_id && stamp_ns == o.stamp_ns;
  }
};

}  // namespace me

namespace std {
template <typename Tag>
struct hash<me::TypedId<Tag>> {
  size_t operator()(const me::TypedId<Tag>& id) const noexcept {
    return std::hash<std::uint64_t>()(id.value());
  }
};
}  // namespace std
