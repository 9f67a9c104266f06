#include "marsupial_explorer/ros/elevation_mapping_node.h"
#include "marsupial_explorer/ros/run_node.h"

int main(int argc, char** argv) {
  return me::runNode<me::ElevationMappingNode>(argc, argv, "elevation_mapping");
}
