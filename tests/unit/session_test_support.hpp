#pragma once
// What the session tests share: a clock the test moves and the participants it makes up.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "swarm/app/session_clock.hpp"
#include "swarm/dds/sample_check.hpp"
#include "swarm_msgs.h"
#include "test_support.hpp"

namespace swarm::test {

inline constexpr long long kMs = 1'000'000;
inline constexpr long long kBootNs = 1'800'000'000'000'000'000LL;  // a wall clock in 2027

/// Time moves only when the session sleeps; `at` runs a step of the test's when the clock passes its time.
class ScriptedClock final : public app::SessionClock {
  public:
    struct Step {
        long long atNs;
        std::function<void()> run;
    };
    explicit ScriptedClock(long long startNs = kBootNs) : nowNs_(startNs) {}
    long long nowNs() const override { return nowNs_; }
    void sleepUntil(long long ns) override { moveTo(stop_ ? nowNs_ : ns); }
    void lingerUntil(long long ns) override { moveTo(ns); }
    bool stopRequested() const override { return stop_; }

    void at(long long ns, std::function<void()> step) { steps_.push_back({ns, std::move(step)}); }
    void requestStop() { stop_ = true; }

  private:
    void moveTo(long long ns) {
        nowNs_ = std::max(nowNs_, ns);
        // By index: a step may schedule more steps.
        for (std::size_t i = 0; i < steps_.size(); ++i) {
            if (steps_[i].run && steps_[i].atNs <= nowNs_) {
                std::function<void()> run = std::move(steps_[i].run);
                steps_[i].run = nullptr;
                run();
            }
        }
    }

    long long nowNs_;
    bool stop_ = false;
    std::vector<Step> steps_;
};

/// The participant the test calls `n`.
inline dds::SenderKey participant(std::uint8_t n) {
    dds::SenderKey key{};
    key.fill(n);
    return key;
}

inline std::string fileText(const std::filesystem::path& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

/// What the world of run `runId` says of a run of `agents` robots on the circle, ticks of 100 ms.
inline msg::RunControl circleRunControl(const std::string& runId, std::uint32_t agents, int maxTicks,
                                        msg::RunState state, long long startNs) {
    msg::RunControl c;
    c.run_id(runId);
    c.scenario_text(fileText(sourcePath("scenarios/circle.textproto")));
    c.agents(agents);
    c.seed(1);
    c.tick_ns(100 * kMs);
    c.max_ticks(static_cast<std::uint32_t>(maxTicks));
    c.r_cov(5.0);
    c.last_change_tick(-1);
    c.start_ns(state == msg::RunState::WAITING ? 0 : startNs);
    c.state(state);
    return c;
}

}  // namespace swarm::test
