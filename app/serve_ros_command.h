// `conchrc serve-ros` (issue 14): the twin behind the real robots' ROS 1 interfaces
// (bridge/serve_ros.h). Registered only when the project is built with CONCHRC_WITH_ROS.
#ifndef CONCHRC_APP_SERVE_ROS_COMMAND_H_
#define CONCHRC_APP_SERVE_ROS_COMMAND_H_

#include <CLI/CLI.hpp>

namespace conchrc::app {

void RegisterServeRosCommand(CLI::App& app);

}  // namespace conchrc::app

#endif  // CONCHRC_APP_SERVE_ROS_COMMAND_H_
