#include "marsupial_explorer/tsdf/tsdf_integrator.h"

#include "marsupial_explorer/common/config_check.h"

namespace me {

void TsdfIntegratorConfig::validate() const {
  check(truncation_distance_m, GT, 0.f, "truncation_distance_m");
  check(max_weight, GT, 0.f, "max_weight");
  check(traversability_band_voxels, GT, 0.f, "traversability_band_voxels");
  state.validate();
  checkOneOf(method, {"projective", "ray"}, "method");
}

TsdfIntegrator::TsdfIntegrator(const Config& config, Layer* layer)
    : config_(config), layer_(layer) {
  config_.validate();
  if (layer_ == nullptr) throw std::invalid_argument("TsdfIntegrator: layer must not be null");
  voxel_size_ = static_cast<float>(layer_->voxelSize());
  trunc_ = config_.truncation_distance_m;
  if (trunc_ <= voxel_size_) {
    throw ConfigError(
        "truncation_distance_m",
        "= " + std::to_string(trunc_) + " must be > the voxel size " + std::to_string(voxel_size_));
  }
  occupied_distance_m_ = config_.state.occupied_distance_voxels * voxel_size_;
  trav_band_m_ = config_.traversability_band_voxels * voxel_size_;
}

std::unique_ptr<TsdfIntegrator> makeTsdfIntegrator(const TsdfIntegratorConfig& config,
                                                   Layer* layer) {
  if (config.method == "ray") return std::make_unique<RayTsdfIntegrator>(config, layer);
  return std::make_unique<ProjectiveTsdfIntegrator>(config, layer);
}

}  // namespace me
