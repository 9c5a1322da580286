#include "swarm/app/exit_code.hpp"

#include <spdlog/spdlog.h>

namespace swarm::app {

Stop stopWith(int exitCode, const std::string& why) {
    spdlog::error("{}", why);
    return exitCode;
}

}  // namespace swarm::app
