#include "swarm/app/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace swarm::app {

ProgressLine::ProgressLine(std::string label, bool wanted)
    : label_(std::move(label)), enabled_(wanted && isatty(STDOUT_FILENO) == 1) {}

void ProgressLine::update(double done, double total, const std::string& detail) {
    if (!due()) {
        return;
    }
    const auto now = std::chrono::steady_clock::now();
    drawn_ = now;
    const double elapsed = std::chrono::duration<double>(now - started_).count();
    char line[512];
    if (total > 0 && done > 0) {
        const double eta = elapsed * (total - done) / done;
        std::snprintf(line, sizeof line, "%s  %.0f/%.0f (%.0f %%)  %s  elapsed %.0f s  ETA %.0f s",
                      label_.c_str(), done, total, 100.0 * done / total, detail.c_str(), elapsed, eta);
    } else {
        std::snprintf(line, sizeof line, "%s  %s  elapsed %.0f s", label_.c_str(), detail.c_str(), elapsed);
    }
    last_ = line;
    // \r and erase-to-end-of-line: the line is rewritten in place.
    std::printf("\r%s\x1b[K", line);
    std::fflush(stdout);
    shown_ = true;
}

void ProgressLine::print(const std::string& line) {
    if (shown_) {
        std::printf("\r\x1b[K");
    }
    std::printf("%s\n", line.c_str());
    if (shown_) {
        std::printf("%s", last_.c_str());
    }
    std::fflush(stdout);
}

void ProgressLine::finish() {
    if (shown_) {
        std::printf("\r\x1b[K");
        std::fflush(stdout);
        shown_ = false;
    }
}

}  // namespace swarm::app
