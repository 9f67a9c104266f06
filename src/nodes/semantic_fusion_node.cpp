#include "marsupial_explorer/ros/semantic_fusion_node.h"
#include "marsupial_explorer/ros/run_node.h"

int main(int argc, char** argv) {
  return me::runNode<me::SemanticFusionNode>(argc, argv, "semantic_fusion");
}
