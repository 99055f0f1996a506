// What `brhpo robot info` prints about a loaded robot: as text for people, as JSON for tools.
#pragma once

#include <string>

#include "robots/loader/robot_model.h"

namespace brhpo {

// Links (mass, geometry), joints (type, parent and child, axis, limits, dynamics), actuators in
// action order, total mass, whether it can be simulated (with the reasons) and the warnings.
std::string RobotReportText(const RobotModel& model);

// The same as one JSON object (keys: name, source_file, floating_base, root_link, total_mass,
// links, joints, actuators, simulatable, reasons, warnings); angles in rad, SI units.
std::string RobotReportJson(const RobotModel& model);

}  // namespace brhpo
