// Marching cubes (tables from Paul Bourke, as shipped with OctoMap) over the grid of voxel centres.
#include "marsupial_explorer/tsdf/tsdf_mesh.h"

#include <octomap/octomap_types.h>
// (MCTables.h needs point3d declared first)
#include <octomap/MCTables.h>

#include <array>

namespace me {

namespace {
// Corner offsets in Bourke's order and the corner pairs of the 12 edges.
constexpr int kCorner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                               {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
constexpr int kEdge[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                              {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};

float traversabilityOf(const TsdfVoxel& a, const TsdfVoxel& b) {
  const float wa = a.traversability_weight, wb = b.traversability_weight;
  if (wa + wb <= 0.f) return kUnknownF;
  return ((wa > 0 ? a.traversability * wa : 0.f) + (wb > 0 ? b.traversability * wb : 0.f)) /
         (wa + wb);
}
}  // namespace

TsdfMesh extractMesh(const Layer& layer, float min_weight) {
  TsdfMesh mesh;
  const int n = layer.voxelsPerSide();
  for (const auto& kv : layer.blocks()) {
    const Vec3i base = kv.first * n;
    for (int z = 0; z < n; ++z) {
      for (int y = 0; y < n; ++y) {
        for (int x = 0; x < n; ++x) {
          std::array<const TsdfVoxel*, 8> c{};
          int cube = 0;
          bool ok = true;
          for (int i = 0; i < 8 && ok; ++i) {
            const Vec3i g = base + Vec3i(x + kCorner[i][0], y + kCorner[i][1], z + kCorner[i][2]);
            c[i] = (x + kCorner[i][0] < n && y + kCorner[i][1] < n && z + kCorner[i][2] < n)
                       ? &kv.second->voxel(layer.linearOfVoxel(g))
                       : layer.voxel(g);
            ok = c[i] != nullptr && c[i]->weight >= min_weight;
            if (ok && c[i]->distance < 0.f) cube |= 1 << i;
          }
          if (!ok || octomap::edgeTable[cube] == 0) continue;
          std::array<Vec3f, 12> vert;
          std::array<float, 12> trav;
          const Vec3d c0 = layer.voxelCenter(base + Vec3i(x, y, z));
          for (int e = 0; e < 12; ++e) {
            if (!(octomap::edgeTable[cube] & (1 << e))) continue;
            const int a = kEdge[e][0], b = kEdge[e][1];
            const float da = c[a]->distance, db = c[b]->distance;
            const float t = da == db ? 0.5f : da / (da - db);
            const Vec3f pa(kCorner[a][0], kCorner[a][1], kCorner[a][2]);
            const Vec3f pb(kCorner[b][0], kCorner[b][1], kCorner[b][2]);
            vert[e] =
                c0.cast<float>() + (pa + t * (pb - pa)) * static_cast<float>(layer.voxelSize());
            trav[e] = traversabilityOf(*c[a], *c[b]);
          }
          for (int i = 0; octomap::triTable[cube][i] != -1; ++i) {
            const int e = octomap::triTable[cube][i];
            mesh.vertices.push_back(vert[e]);
            mesh.traversability.push_back(trav[e]);
            mesh.colors.push_back(traversabilityColor(trav[e]));
          }
        }
      }
    }
  }
  return mesh;
}

}  // namespace me
