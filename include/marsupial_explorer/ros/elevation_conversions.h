// Conversions of the elevation module to standard ROS messages: OccupancyGrid (0-100 = risk, -1
// unknown) and a T^g-coloured PointCloud2 out (clouds in: ros/cloud_decode.h). Pure functions,
// thread-safe.
#pragma once

#include "marsupial_explorer/common/traversability_grid.h"
#include "marsupial_explorer/common/types.h"

#include <nav_msgs/OccupancyGrid.h>
#include <sensor_msgs/PointCloud2.h>

#include <vector>

namespace me {

/// Occupancy value of a traversability: -1 unknown, else round(100 · (1 - T^g)), which is
/// 100·R below the hard limits and 100 past them.
std::int8_t occupancyFromTraversability(float traversability);

/// The grid as a nav_msgs/OccupancyGrid (same cells, row-major from the origin corner).
nav_msgs::OccupancyGrid toOccupancyGrid(const TraversabilityGrid& grid);

/// Every cell with a known height as a point (x, y, z, rgb, traversability), rgb from
/// traversabilityColor() (grey where T^g is unknown).
sensor_msgs::PointCloud2 toElevationCloud(const TraversabilityGrid& grid);

}  // namespace me
