// The cell's controller chains: what each robot agent's controllers drive (the arms' joints,
// end-effector sites and fingers; the youBot base's joints and body), read from the cell file's
// robots[i].controllers and checked against the compiled model. The one place these names live:
// the execution manager, the bridge's mirror and its grasp holds all take them from here.
#ifndef CONCHRC_TWIN_CELL_CONTROLLERS_H_
#define CONCHRC_TWIN_CELL_CONTROLLERS_H_

#include <mujoco/mujoco.h>
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "control/execution_config.h"
#include "twin/cell_config.h"

namespace conchrc::twin {

// Reads `node` (robots[i].controllers, at dotted key `path`: a mapping from a robot agent's name,
// baxter_left, baxter_right, youbot_arm or youbot_base, to its chain) into `chains`. Throws
// CellConfigError naming the file, line and key of an unknown agent, a missing or malformed name
// list, or a key that does not belong to the agent's kind (arm or base).
void ParseControllers(const YAML::Node& node, const std::string& source, const std::string& path,
                      std::vector<ControllerChainConfig>* chains);

// Throws CellConfigError if an agent's chain is given by two robots (naming both).
void CheckControllersUnique(const CellConfig& config);

// The chains as the execution manager's names, each checked in `model` (the cell compiled from
// `config`): every joint and finger has its servo, the site and the bodies exist. Throws
// CellConfigError naming the file and key (robots[i].controllers.<agent>.<key>) of a name the
// model lacks. Agents without a chain keep empty names (a cell without the youBot compiles; the
// execution manager refuses to run it).
control::ControllerNames ResolveControllerNames(const CellConfig& config, const mjModel& model);

}  // namespace conchrc::twin

#endif  // CONCHRC_TWIN_CELL_CONTROLLERS_H_
