#include "marsupial_explorer/ros/graph_visualizer_node.h"
#include "marsupial_explorer/ros/run_node.h"

int main(int argc, char** argv) {
  return me::runNode<me::GraphVisualizerNode>(argc, argv, "graph_visualizer");
}
