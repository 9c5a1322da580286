#include "swarm/app/console.hpp"

#include <cstdio>

namespace swarm::app {

void tell(const std::string& line) {
    std::fputs((line + "\n").c_str(), stdout);
    std::fflush(stdout);
}

void complain(const std::string& line) {
    std::fputs((line + "\n").c_str(), stderr);
    std::fflush(stderr);
}

}  // namespace swarm::app
