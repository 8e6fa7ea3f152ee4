// `conchrc bridge` (issue 14): the planners, the task planner, the execution manager and
// perception drive the real cell over ROS 1 (or `conchrc serve-ros` standing in for it), with
// the run folder exactly as `conchrc run` writes it. See docs/bridge.md.
#ifndef CONCHRC_APP_BRIDGE_COMMAND_H_
#define CONCHRC_APP_BRIDGE_COMMAND_H_

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace conchrc::app {

void RegisterBridgeCommand(CLI::App& app, std::vector<std::string> arguments);

}  // namespace conchrc::app

#endif  // CONCHRC_APP_BRIDGE_COMMAND_H_
