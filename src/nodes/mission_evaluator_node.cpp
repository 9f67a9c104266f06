#include "marsupial_explorer/ros/mission_evaluator_node.h"
#include "marsupial_explorer/ros/run_node.h"

int main(int argc, char** argv) {
  return me::runNode<me::MissionEvaluatorNode>(argc, argv, "mission_evaluator");
}
