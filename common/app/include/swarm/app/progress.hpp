#pragma once
/// A progress line on the terminal ("what is running, how far, coverage so far, elapsed, ETA"), rewritten
/// in place. It prints nothing when standard output is not a terminal, so logs and pipes stay clean.

#include <chrono>
#include <string>

namespace swarm::app {

class ProgressLine {
  public:
    /// `label` leads the line, e.g. "swarm sim circle". Drawn only when `wanted` and stdout is a terminal.
    explicit ProgressLine(std::string label, bool wanted = true);
    ~ProgressLine() { finish(); }
    ProgressLine(const ProgressLine&) = delete;
    ProgressLine& operator=(const ProgressLine&) = delete;

    /// `done` of `total` units (ticks, runs) and what to show so far; redrawn at most ten times a second.
    /// The ETA assumes the rest goes as fast as what is done.
    void update(double done, double total, const std::string& detail);
    /// Prints `line` (and a newline) above the progress line.
    void print(const std::string& line);
    /// Clears the line (also done on destruction).
    void finish();

    bool enabled() const { return enabled_; }
    /// Whether update() would draw now: lets callers skip computing a detail that would not be shown.
    bool due() const {
        return enabled_ && std::chrono::steady_clock::now() - drawn_ >= std::chrono::milliseconds(100);
    }

  private:
    std::string label_;
    bool enabled_;
    bool shown_ = false;
    std::string last_;
    std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
    std::chrono::steady_clock::time_point drawn_{};
};

}  // namespace swarm::app
