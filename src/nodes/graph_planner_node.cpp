#include "marsupial_explorer/ros/graph_planner_node.h"
#include "marsupial_explorer/ros/run_node.h"

int main(int argc, char** argv) {
  return me::runNode<me::GraphPlannerNode>(argc, argv, "graph_planner_node");
}
