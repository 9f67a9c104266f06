#include "marsupial_explorer/ros/graph_handoff_node.h"
#include "marsupial_explorer/ros/run_node.h"

int main(int argc, char** argv) {
  return me::runNode<me::GraphHandoffNode>(argc, argv, "graph_handoff_node");
}
