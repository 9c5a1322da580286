#include "swarm/config/data_dir.hpp"

#include <cstdlib>
#include <filesystem>

namespace swarm::config {

std::string dataDir() {
    if (const char* env = std::getenv("SWARM_DATA_DIR"); env != nullptr && *env != '\0') {
        return env;
    }
    return SWARM_DEFAULT_DATA_DIR;
}

std::string resolveScenarioPath(const std::string& scenario) {
    if (std::filesystem::exists(scenario)) {
        return scenario;
    }
    const std::filesystem::path builtIn =
        std::filesystem::path(dataDir()) / "scenarios" / (scenario + ".textproto");
    return std::filesystem::exists(builtIn) ? builtIn.string() : scenario;
}

}  // namespace swarm::config
