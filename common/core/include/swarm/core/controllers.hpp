#pragma once
/// The controllers a scenario can choose, by their parameters, and the one table of them. Each parameter
/// struct names its controller (name()) and builds one (make()); a new controller is its file, its parameters
/// in ControllerSpec and one line in the table of controllers.cpp (docs/controllers.md, "Your own
/// controller").

#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "swarm/core/baselines.hpp"
#include "swarm/core/controller.hpp"
#include "swarm/core/disperse.hpp"
#include "swarm/core/dvf.hpp"

namespace swarm::core {

/// Which controller the robots run, with its parameters (OAVFA is VFA with an obstacle repulsion).
using ControllerSpec =
    std::variant<DvfParams, VirtualForceParams, KMeansDccParams, BapsParams, DisperseParams>;

/// The names a scenario or --controller can choose, in the order of docs/controllers.md.
const std::vector<std::string>& controllerNames();

/// The spec of the controller `name` with its defaults; nothing for an unknown name.
std::optional<ControllerSpec> defaultController(const std::string& name);

/// A new controller for one robot.
std::unique_ptr<Controller> makeController(const ControllerSpec& spec, const RobotParams& robot);

/// The controller's name as scenarios and summary.json spell it ("dvf", "vfa", "oavfa", "kmeans-dcc", ...).
std::string controllerName(const ControllerSpec& spec);

/// The parameters of the field the robots share, when the controller has one (BAPS's pheromone; a
/// parameter struct says so with sharedField()).
std::optional<PheromoneParams> sharedPheromone(const ControllerSpec& spec);

}  // namespace swarm::core
