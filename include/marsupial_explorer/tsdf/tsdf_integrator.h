// Integrates range scans into a TSDF Layer with fused traversability (paper §III-B). Two methods
// share one voxel update: ProjectiveTsdfIntegrator (each voxel in the observed blocks is projected
// into the scan's range image: cost grows with the observed volume, not the number of points) and
// RayTsdfIntegrator (voxblox-style ray casting, rays grouped by end voxel; the per-point
// reference). Not thread-safe: one integrator writes one layer.
#pragma once

#include "marsupial_explorer/tsdf/layer.h"
#include "marsupial_explorer/tsdf/range_image.h"

#include <memory>
#include <string>
#include <vector>

namespace me {

struct TsdfIntegratorConfig {
  float truncation_distance_m = 0.3f;  //!< TSDF truncation band half-width [m], > 0
  float max_weight = 1e4f;             //!< fused weights are capped here
  bool distance_weighting = true;      //!< weight 1 / range² (ranges below 1 m count as 1 m)
  bool behind_surface_dropoff = true;  //!< weight falls linearly behind the surface (voxblox)
  //! sdf = point-to-plane distance to the pixel's surface estimate (else along the ray), and
  //! weights scaled by |cos(ray, normal)|
  bool incidence_correction = true;
  //! T^s is fused only for updates with |sdf| <= this · voxel size; a voxel whose fused distance
  //! is not occupied drops its T^s (paper: traversability only in occupied voxels) [voxels]
  float traversability_band_voxels = 1.0f;
  StateConfig state;
  std::string method = "projective";  //!< "projective" or "ray"
  bool group_rays = true;             //!< ray method: points ending in one voxel cast once
  void validate() const;
};

/// Counters of one integration.
struct TsdfIntegrationStats {
  std::size_t points = 0;  //!< points binned into the range image
  std::size_t rays = 0;    //!< pixels (projective) or cast rays (ray)
  std::size_t voxel_updates = 0;
  std::size_t blocks_touched = 0;
  std::size_t blocks_allocated = 0;
  std::size_t blocks_projected = 0;  //!< projective: candidate blocks whose voxels were projected
};

class TsdfIntegrator {
 public:
  using Config = TsdfIntegratorConfig;
  TsdfIntegrator(const Config& config, Layer* layer);
  virtual ~TsdfIntegrator() = default;
  const Config& config() const { return config_; }

  /// Fuses one scan, given as a range image in the sensor frame S, at pose T_W_S.
  virtual TsdfIntegrationStats integrate(const Transform& T_W_S, const RangeImage& image) = 0;

  /// One weighted update of a voxel with a (truncated) signed distance and T^s (NaN = none).
  void updateVoxel(TsdfVoxel* v, float sdf, float weight, float traversability) const {
    const float w_new = v->weight + weight;
    v->distance = (v->distance * v->weight + sdf * weight) / w_new;
    v->weight = w_new < config_.max_weight ? w_new : config_.max_weight;
    if (v->distance >= occupied_distance_m_) {
      v->traversability = kUnknownF;
      v->traversability_weight = 0.f;
    } else if (traversability == traversability && std::fabs(sdf) <= trav_band_m_) {
      const float tw = v->traversability_weight + weight;
      v->traversability =
          v->traversability_weight > 0.f
              ? (v->traversability * v->traversability_weight + traversability * weight) / tw
              : traversability;
      v->traversability_weight = tw < config_.max_weight ? tw : config_.max_weight;
    }
  }
  /// Ray weight for a measured range m, the voxel's signed distance sdf and the incidence cosine
  /// (grazing rays measure distance worst).
  float weight(float range_m, float sdf, float incidence_cos) const {
    float w = config_.incidence_correction ? incidence_cos : 1.f;
    if (config_.distance_weighting) {
      const float r = range_m > 1.f ? range_m : 1.f;
      w /= r * r;
    }
    if (config_.behind_surface_dropoff && sdf < -voxel_size_) {
      w *= (trunc_ + sdf) / (trunc_ - voxel_size_);
    }
    return w;
  }

 protected:
  Config config_;
  Layer* layer_;
  float trunc_;
  float voxel_size_;
  float occupied_distance_m_;
  float trav_band_m_;
};

class ProjectiveTsdfIntegrator : public TsdfIntegrator {
 public:
  ProjectiveTsdfIntegrator(const Config& config, Layer* layer) : TsdfIntegrator(config, layer) {}
  TsdfIntegrationStats integrate(const Transform& T_W_S, const RangeImage& image) override;

 private:
  struct Tiles;
  /// What a voxel needs from its pixel, packed (32 bytes) for cache locality.
  struct Pixel {
    Vec3f normal_S = Vec3f::Zero();  //!< zero: distance along the ray
    float plane_offset = 0.f;        //!< normal · surface point
    float range_m = -1.f;            //!< < 0: empty pixel
    float weight = 0.f;              //!< distance and incidence weight of the ray
    float traversability = kUnknownF;
    std::uint32_t kind = 0;
  };
  void packPixels(const RangeImage& image, const Eigen::Matrix3f& R_W_S);
  /// Updates the voxels of the block at `index`; *block may be nullptr (not allocated): the block
  /// is then allocated at its first voxel update, so a block no ray updates is never allocated.
  std::size_t integrateBlock(const Vec3i& index, Block** block, const Transform& T_S_W,
                             const RangeImage& image) const;
  /// For a voxel whose centre's pixel has no ray (between sparse rays, at the edge of the field of
  /// view): the pixel of the ray that crosses the voxel's cube nearest to its centre, as a
  /// voxel-wise ray caster would see it, and the centre's distance along that ray; nullptr when
  /// no ray crosses it.
  const Pixel* rayThroughVoxel(const Vec3f& c_S, float r, float fr, float fc,
                               const Eigen::Matrix3f& R_W_S, const RangeImageGeometry& g,
                               float* along) const;
  std::vector<Pixel> pixels_;
  std::vector<Vec3f> directions_W_;  //!< unit ray direction per pixel, rotated into the world
};

class RayTsdfIntegrator : public TsdfIntegrator {
 public:
  RayTsdfIntegrator(const Config& config, Layer* layer) : TsdfIntegrator(config, layer) {}
  TsdfIntegrationStats integrate(const Transform& T_W_S, const RangeImage& image) override;

 private:
  struct Ray {
    Vec3d origin_W, end_W, normal_W;  //!< normal zero when unknown
    float range_m = 0.f;
    bool hit = true;
    float incidence_cos = 1.f;
    float traversability = kUnknownF;
  };
  std::size_t castRay(const Ray& ray, TsdfIntegrationStats* stats);
};

/// The integrator named by config.method.
std::unique_ptr<TsdfIntegrator> makeTsdfIntegrator(const TsdfIntegratorConfig& config,
                                                   Layer* layer);

}  // namespace me
