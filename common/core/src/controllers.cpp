#include "swarm/core/controllers.hpp"

#include <algorithm>
#include <utility>

namespace swarm::core {

namespace {

/// Every controller, by name, with its defaults: the one line a new controller adds.
const std::vector<std::pair<std::string, ControllerSpec>>& table() {
    static const std::vector<std::pair<std::string, ControllerSpec>> controllers = [] {
        VirtualForceParams oavfa;
        oavfa.obstacleRepulsion = oavfa.repulsion;
        return std::vector<std::pair<std::string, ControllerSpec>>{
            {"dvf", DvfParams{}},               // the paper's (docs/algorithm.md)
            {"vfa", VirtualForceParams{}},      // Zou and Chakrabarty 2003
            {"oavfa", oavfa},                   // Rout and Roy 2016
            {"kmeans-dcc", KMeansDccParams{}},  // Yu et al. 2021
            {"baps", BapsParams{}},             // Na et al. 2021
            {"disperse", DisperseParams{}},     // the example of docs/controllers.md
        };
    }();
    return controllers;
}

}  // namespace

const std::vector<std::string>& controllerNames() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> all;
        for (const auto& [name, defaults] : table()) {
            all.push_back(name);
        }
        return all;
    }();
    return names;
}

std::optional<ControllerSpec> defaultController(const std::string& name) {
    const auto& all = table();
    const auto found =
        std::find_if(all.begin(), all.end(), [&](const auto& entry) { return entry.first == name; });
    return found != all.end() ? std::optional(found->second) : std::nullopt;
}

std::unique_ptr<Controller> makeController(const ControllerSpec& spec, const RobotParams& robot) {
    return std::visit([&](const auto& params) { return params.make(robot); }, spec);
}

std::string controllerName(const ControllerSpec& spec) {
    return std::visit([](const auto& params) { return std::string(params.name()); }, spec);
}

std::optional<PheromoneParams> sharedPheromone(const ControllerSpec& spec) {
    return std::visit(
        [](const auto& params) -> std::optional<PheromoneParams> {
            if constexpr (requires { params.sharedField(); }) {
                return params.sharedField();
            } else {
                return std::nullopt;
            }
        },
        spec);
}

}  // namespace swarm::core
