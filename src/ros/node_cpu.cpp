// The CPU a ROS node uses: its pid from its own XML-RPC server, its time from /proc.
#include "marsupial_explorer/ros/node_cpu.h"

#include "marsupial_explorer/evaluation/mission_metrics.h"  // kNoValue

#include <ros/master.h>
#include <ros/network.h>
#include <ros/this_node.h>
#include <xmlrpcpp/XmlRpcClient.h>

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace me {

double processCpuS(int pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(f, line)) return kNoValue;
  // Fields after the command name (which may hold spaces) in parentheses.
  const auto close = line.rfind(')');
  if (close == std::string::npos) return kNoValue;
  std::istringstream in(line.substr(close + 2));
  std::string field;
  double utime = kNoValue, stime = kNoValue;
  for (int i = 3; in >> field; ++i) {
    if (i == 14) utime = std::atof(field.c_str());
    if (i == 15) {
      stime = std::atof(field.c_str());
      break;
    }
  }
  return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

int nodePid(const std::string& node) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  args[1] = node;
  if (!ros::master::execute("lookupNode", args, result, payload, false)) return -1;
  std::string host;
  std::uint32_t port = 0;
  if (!ros::network::splitURI(static_cast<std::string>(payload), host, port)) return -1;
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpc::XmlRpcValue req, res;
  req[0] = ros::this_node::getName();
  if (!client.execute("getPid", req, res) || res.getType() != XmlRpc::XmlRpcValue::TypeArray ||
      res.size() < 3 || res[2].getType() != XmlRpc::XmlRpcValue::TypeInt) {
    return -1;
  }
  return static_cast<int>(res[2]);
}

}  // namespace me
