#include "marsupial_explorer/ros/trav_tsdf_node.h"
#include "marsupial_explorer/ros/run_node.h"

int main(int argc, char** argv) {
  return me::runNode<me::TravTsdfNode>(argc, argv, "trav_tsdf_node");
}
