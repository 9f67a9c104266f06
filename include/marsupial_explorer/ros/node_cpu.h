// The CPU a ROS node uses, for the mission evaluator's per-node CPU table: the node's pid from
// its XML-RPC server (getPid, through the master's lookupNode) and its user + system time from
// /proc/<pid>/stat. Linux only.
#pragma once

#include <string>

namespace me {

/// User + system CPU time of a process [s], NaN if it cannot be read.
double processCpuS(int pid);

/// The pid of a ROS node (its XML-RPC getPid), -1 when it cannot be asked.
int nodePid(const std::string& node);

}  // namespace me
