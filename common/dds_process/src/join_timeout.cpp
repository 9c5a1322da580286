#include "swarm/dds_process/join_timeout.hpp"

namespace swarm::app {

double defaultJoinTimeoutSeconds(int agents) {
    return 20.0 + 0.1 * agents;
}

}  // namespace swarm::app
