#include "marsupial_explorer/sim/rgbd_model.h"

#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/sim/ray_fan.h"
#include "marsupial_explorer/sim/world_builder.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

namespace me {
namespace {

inline double hash3(std::int64_t x, std::int64_t y, std::int64_t z) {
  std::uint64_t h = static_cast<std::uint64_t>(x) * 0x8DA6B343ull ^
                    static_cast<std::uint64_t>(y) * 0xD8163841ull ^
                    static_cast<std::uint64_t>(z) * 0xCB1AB31Full;
  h ^= h >> 33;
  h *= 0xFF51AFD7ED558CCDull;
  h ^= h >> 33;
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

// Gamma 1/2.2 encoding of linear [0, 1] values through a table (4096 steps).
struct GammaTable {
  std::array<std::uint8_t, 4097> v;
  GammaTable() {
    for (int i = 0; i <= 4096; ++i) {
      v[i] = static_cast<std::uint8_t>(std::lround(255.0 * std::pow(i / 4096.0, 1.0 / 2.2)));
    }
  }
};
const GammaTable kGamma;

inline std::uint8_t toByte(double linear) {
  const double c = linear <= 0.0 ? 0.0 : (linear >= 1.0 ? 1.0 : linear);
  return kGamma.v[static_cast<int>(c * 4096.0 + 0.5)];
}

}  // namespace

void RgbdModel::Config::validate() const {
  check(width, GE, 1, "width");
  check(height, GE, 1, "height");
  checkInRange(horizontal_fov_deg, 1.0, 170.0, "horizontal_fov_deg");
  checkInRange(vertical_fov_deg, 1.0, 170.0, "vertical_fov_deg");
  check(min_depth_m, GE, 0.0, "min_depth_m");
  check(max_depth_m, GT, min_depth_m, "max_depth_m");
  check(max_depth_m, LE, 65.0, "max_depth_m");  // 16-bit millimetres
  check(depth_noise_per_m, GE, 0.0, "depth_noise_per_m");
  check(color_range_m, GT, 0.0, "color_range_m");
  check(headlight_range_m, GT, 0.0, "headlight_range_m");
  checkInRange(ambient, 0.0, 1.0, "ambient");
  check(exposure, GT, 0.0, "exposure");
  checkInRange(pixel_noise, 0.0, 1.0, "pixel_noise");
}

RgbdModel::RgbdModel(const Config& config) : config_(config) {
  config_.validate();
  const double deg = M_PI / 180.0;
  K_.width = config_.width;
  K_.height = config_.height;
  K_.fx = 0.5 * config_.width / std::tan(0.5 * config_.horizontal_fov_deg * deg);
  K_.fy = 0.5 * config_.height / std::tan(0.5 * config_.vertical_fov_deg * deg);
  K_.cx = 0.5 * (config_.width - 1);
  K_.cy = 0.5 * (config_.height - 1);
  rays_C_.resize(static_cast<std::size_t>(K_.width) * K_.height);
  for (int v = 0; v < K_.height; ++v) {
    for (int u = 0; u < K_.width; ++u) {
      // ROS / OpenCV convention: the centre of pixel (u, v) is at (u, v).
      rays_C_[v * K_.width + u] = Vec3d((u - K_.cx) / K_.fx, (v - K_.cy) / K_.fy, 1.0).normalized();
    }
  }
}

namespace {

// Value-noise lattice, tiled every 32 cells: hashed once, looked up per pixel.
struct NoiseLattice {
  static constexpr int kN = 32;
  std::array<float, kN * kN * kN> v;
  NoiseLattice() {
    for (int z = 0; z < kN; ++z) {
      for (int y = 0; y < kN; ++y) {
        for (int x = 0; x < kN; ++x) v[(z * kN + y) * kN + x] = static_cast<float>(hash3(x, y, z));
      }
    }
  }
  float at(std::int64_t x, std::int64_t y, std::int64_t z) const {
    return v[((z & (kN - 1)) * kN + (y & (kN - 1))) * kN + (x & (kN - 1))];
  }
};
const NoiseLattice kLattice;

}  // namespace

namespace {

__attribute__((always_inline)) inline double textureAt(const Vec3d& p, double scale,
                                                       double amplitude) {
  const double qx = p.x() / scale, qy = p.y() / scale, qz = p.z() / scale;
  const double fx = std::floor(qx), fy = std::floor(qy), fz = std::floor(qz);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy),
             iz = static_cast<std::int64_t>(fz);
  auto smooth = [](double t) { return t * t * (3.0 - 2.0 * t); };
  const double wx = smooth(qx - fx), wy = smooth(qy - fy), wz = smooth(qz - fz);
  auto lerp = [](double a, double b, double t) { return a + (b - a) * t; };
  const NoiseLattice& L = kLattice;
  const double x00 = lerp(L.at(ix, iy, iz), L.at(ix + 1, iy, iz), wx);
  const double x10 = lerp(L.at(ix, iy + 1, iz), L.at(ix + 1, iy + 1, iz), wx);
  const double x01 = lerp(L.at(ix, iy, iz + 1), L.at(ix + 1, iy, iz + 1), wx);
  const double x11 = lerp(L.at(ix, iy + 1, iz + 1), L.at(ix + 1, iy + 1, iz + 1), wx);
  const double acc = lerp(lerp(x00, x10, wy), lerp(x01, x11, wy), wz);
  return 1.0 + amplitude * (2.0 * acc - 1.0);
}

// std::round for 0 <= x < 2^52: x - trunc(x) is exact, so the half-way test is too.
inline double roundNonNegative(double x) {
  if (!(x < 4.5e15)) return std::round(x);
  const double t = static_cast<double>(static_cast<std::int64_t>(x));
  return x - t >= 0.5 ? t + 1.0 : t;
}

}  // namespace

double RgbdModel::texture(const Vec3d& p, double scale, double amplitude) {
  return textureAt(p, scale, amplitude);
}

RgbdFrame RgbdModel::render(const World& world, const Transform& T_W_C, std::uint64_t seed) const {
  const Config& c = config_;
  RgbdFrame f;
  f.K = K_;
  const std::size_t n = rays_C_.size();
  f.rgb.assign(3 * n, 0);
  f.depth_mm.assign(n, 0);
  f.labels.assign(n, kNoTerrainClass);
  SplitMix64 rng(seed * 0xD1342543DE82EF95ull + 0x51ull);
  const Mat3d R = T_W_C.linear();
  const Vec3d o = T_W_C.translation();
  const double cast = std::max(c.color_range_m, c.max_depth_m);
  const double inv_light2 = 1.0 / (c.headlight_range_m * c.headlight_range_m);
  // All pixels share the origin: cast them through a RayFan (World::raycast()'s answers exactly),
  // each kTile × kTile tile testing only the primitives that meet its pyramid. Pixels are still
  // visited in order, as the noise draws are.
  constexpr int kTile = 16;
  const RayFan fan(world, o, cast);
  const int W = K_.width, H = K_.height;
  const int tiles_u = (W + kTile - 1) / kTile;
  std::vector<std::vector<std::uint32_t>> candidates(tiles_u);
  for (int v0 = 0; v0 < H; v0 += kTile) {
    const int v1 = std::min(v0 + kTile, H) - 1;
    for (int tu = 0; tu < tiles_u; ++tu) {
      // The tile's pyramid widened by half a pixel: x / z in [x_lo, x_hi], y / z in [y_lo, y_hi].
      const int u0 = tu * kTile, u1 = std::min(u0 + kTile, W) - 1;
      const double x_lo = (u0 - 0.5 - K_.cx) / K_.fx, x_hi = (u1 + 0.5 - K_.cx) / K_.fx;
      const double y_lo = (v0 - 0.5 - K_.cy) / K_.fy, y_hi = (v1 + 0.5 - K_.cy) / K_.fy;
      const Vec3d n_C[4] = {Vec3d(1.0, 0.0, -x_lo), Vec3d(-1.0, 0.0, x_hi), Vec3d(0.0, 1.0, -y_lo),
                            Vec3d(0.0, -1.0, y_hi)};
      RayFan::Plane planes[4];
      for (int i = 0; i < 4; ++i) planes[i].n_W = (R * n_C[i]).normalized();
      fan.cull(planes, 4, nullptr, &candidates[tu]);
    }
    for (int v = v0; v <= v1; ++v) {
      for (int u = 0; u < W; ++u) {
        const std::size_t k = static_cast<std::size_t>(v) * W + u;
        const std::uint64_t draw = rng.next();
        const Vec3d d_W = R * rays_C_[k];
        const auto hit = fan.cast(d_W, candidates[u / kTile]);
        if (!hit) continue;
        f.labels[k] = static_cast<std::uint8_t>(hit->terrain_class);
        // Depth: z along the optical axis, noise sigma = k·z².
        const double z = hit->distance_m * rays_C_[k].z();
        const double z_noisy = z + c.depth_noise_per_m * z * z * rng.approxNormal();
        if (z >= c.min_depth_m && z <= c.max_depth_m && z_noisy > 0.0) {
          f.depth_mm[k] =
              static_cast<std::uint16_t>(std::min(65535.0, roundNonNegative(z_noisy * 1000.0)));
        }
        if (hit->distance_m > c.color_range_m) continue;
        const MaterialInfo& m = materialInfo(hit->material);
        const double tex = textureAt(hit->point_W, m.texture_scale_m, m.texture_amplitude);
        const double cos_inc = std::max(0.0, -hit->normal_W.dot(d_W));
        const double d2 = hit->distance_m * hit->distance_m;
        const double light = c.ambient + cos_inc / (1.0 + d2 * inv_light2);
        const double gain = c.exposure * tex * light;
        for (int ch = 0; ch < 3; ++ch) {
          const double noise =
              c.pixel_noise *
              ((static_cast<double>((draw >> (16 * ch)) & 0xFFFF) * (1.0 / 65535.0)) - 0.5) * 2.0;
          f.rgb[3 * k + ch] = toByte(m.albedo_rgb[ch] * gain + noise);
        }
      }
    }
  }
  return f;
}

}  // namespace me
