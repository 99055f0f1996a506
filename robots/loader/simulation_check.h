// CheckSimulation: can sim/ build a multibody from this RobotModel, and if not, why.
//
// A RobotModel is valid data whenever LoadRobot returned it; some valid URDFs still describe
// something a physics engine cannot move (RViz-only descriptions without <inertial>). The
// reasons found:
//   - a moving body without mass: the links welded (fixed joints) to the child of a moving
//     joint, or to a floating root, have no <inertial> at all;
//   - a <joint type="floating"> inside the tree (only a floating root is supported);
//   - an actuator on a joint that cannot carry one (cannot happen for a loaded model).
#pragma once

#include <string>
#include <vector>

#include "robots/loader/robot_model.h"

namespace brhpo {

struct SimulationCheck {
  bool ok = true;
  std::vector<std::string> reasons;  // one sentence each, naming the link or joint; empty if ok
};

SimulationCheck CheckSimulation(const RobotModel& model);

// Throws brhpo::Error "<source_file>: error: cannot be simulated: <reasons joined by '; '>"
// unless CheckSimulation(model).ok.
void RequireSimulatable(const RobotModel& model);

}  // namespace brhpo
