// Writes a mission's report directory: report.md (headline figures, definitions, timeline,
// per-node CPU), metrics.json, coverage.png (explored volume over time, per robot and combined)
// and map.png (top-down world with both trajectories, the graphs' nodes and frontiers, the
// deployment zone and the true barrier). OpenCV for the pictures. Not thread-safe.
#pragma once

#include "marsupial_explorer/evaluation/coverage_tracker.h"
#include "marsupial_explorer/evaluation/mission_metrics.h"
#include "marsupial_explorer/sim/world.h"

#include <string>
#include <vector>

namespace me {

class ReportWriter {
 public:
  struct Config {
    double map_resolution_m = 0.1;                  //!< top-down render pixel [m], > 0
    int map_scale = 2;                              //!< pixels per render pixel in map.png, >= 1
    int plot_width_px = 900, plot_height_px = 520;  //!< coverage.png, >= 200 × 150
    void validate() const;
  };

  ReportWriter(const World& world, const Config& config);

  /// Creates `dir` (and parents) and writes the four files; returns their paths. Throws
  /// std::runtime_error naming the file that cannot be written.
  std::vector<std::string> write(const std::string& dir, const MissionMetrics& metrics,
                                 const CoverageTracker& coverage) const;

  /// The pieces, for tests and tools.
  static std::string markdown(const MissionSummary& s, const MissionMetrics& metrics);
  void writeCoveragePlot(const std::string& path, const CoverageTracker& coverage,
                         const MissionSummary& s) const;
  void writeMap(const std::string& path, const MissionMetrics& metrics,
                const CoverageTracker& coverage, const MissionSummary& s) const;

 private:
  const World* world_;
  Config config_;
};

}  // namespace me
