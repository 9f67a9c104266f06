#include "marsupial_explorer/ros/mission_sim_node.h"
#include "marsupial_explorer/ros/run_node.h"

int main(int argc, char** argv) {
  return me::runNode<me::MissionSimNode>(argc, argv, "mission_sim_node");
}
