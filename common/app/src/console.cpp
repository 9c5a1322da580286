#include "swarm/app/console.hpp"

#include <cstdarg>
#include <cstdio>

namespace swarm::app {

namespace {

void write(std::FILE* to, const char* format, va_list args) {
    std::vfprintf(to, format, args);
    std::fflush(to);
}

}  // namespace

void tell(const std::string& line) {
    tellf("%s\n", line.c_str());
}

void complain(const std::string& line) {
    complainf("%s\n", line.c_str());
}

void tellf(const char* format, ...) {
    va_list args;
    va_start(args, format);
    write(stdout, format, args);
    va_end(args);
}

void complainf(const char* format, ...) {
    va_list args;
    va_start(args, format);
    write(stderr, format, args);
    va_end(args);
}

}  // namespace swarm::app
