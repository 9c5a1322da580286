#pragma once
/// The `swarm` command's subcommands. Each returns the process exit code: 0 success, 1 a failure
/// while running (a file that cannot be written), 2 bad input (nothing was started).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "swarm/app/exit_code.hpp"
#include "swarm/config/scenario.hpp"
#include "swarm/dds/node.hpp"
#include "swarm/record/run_record.hpp"

namespace swarm::cli {

using app::kExitBadInput;
using app::kExitFailure;
using app::kExitOk;

/// Most agent processes one `swarm run` starts (flag or scenario file); `swarm sim` takes more robots.
inline constexpr int kMaxRunAgents = 1000;

/// Where maps/ and scenarios/ are found when a scenario is named rather than given by path.
std::string dataDir();

/// A scenario argument as a file: an existing path is used as is; otherwise a built-in name such
/// as "circle" or "paper/p01" resolves to DATA/scenarios/NAME.textproto.
std::string resolveScenarioPath(const std::string& scenario);

struct SimOptions {
    std::string scenario;
    config::Overrides overrides;
    std::optional<std::string> outDir;
};
int runSim(const SimOptions& options);

struct RunOptions {
    std::string scenario;
    config::Overrides overrides;
    std::optional<int> domain;                ///< default: a free one
    dds::NetworkOptions network;              ///< the domain and transport are set by the run
    std::optional<dds::Transport> transport;  ///< unset: chosen by the swarm's size (network_choice.hpp)
    bool discoveryServer = false;             ///< start a Fast DDS Discovery Server for the run
    std::optional<std::string> outDir;
    double maxSeconds = 600;
    std::optional<double> joinTimeoutSeconds;  ///< the world's; default 20 s + 0.1 s per agent
    bool quiet = false;
    /// Every process in its own network namespace on one bridge, UDP only, with `kernel` impairment
    /// between agent hosts (docs/network.md).
    bool netns = false;
    record::KernelImpairment kernel;
    std::optional<int> webPort;  ///< the monitor serves the live dashboard on 127.0.0.1:webPort
    bool secure = false;         ///< DDS Security with keys made for the run (docs/security.md)
    bool keepKeys = false;       ///< leave RUN_DIR/keys after the run
};
/// `swarm run`: world, monitor and one agent process per robot.
int runDistributed(const RunOptions& options);

struct BenchPaperOptions {
    int reps = 30;
    int threads = 0;         ///< 0: one per core
    std::string resultsDir;  ///< default DATA/docs/results
};
int runBenchPaper(const BenchPaperOptions& options);

struct BenchBaselinesOptions {
    int reps = 30;
    int distributedReps = 0;    ///< runs per problem and controller as real processes (seeds 1..K); 0: none
    int threads = 0;            ///< 0: one per core
    std::string resultsDir;     ///< default DATA/docs/results
    std::string runsDir;        ///< the distributed runs' directories; default runs/bench-baselines
    std::vector<int> problems;  ///< of Table 8's problems, only these; empty: all six
};
/// `swarm bench baselines`: Table 8's problems with every controller, beside the paper's Table 8.
int runBenchBaselines(const BenchBaselinesOptions& options);

struct BenchLossOptions {
    std::string scenario = "paper/p03";
    int reps = 30;
    int threads = 0;         ///< 0: one per core
    std::string resultsDir;  ///< default DATA/docs/results
};
/// `swarm bench loss`: the loss 0-50 % and latency 0-500 ms sweeps in the simulator.
int runBenchLoss(const BenchLossOptions& options);

struct BenchNoiseOptions {
    int reps = 30;            ///< simulated runs per condition
    int distributedReps = 2;  ///< distributed runs per condition (0: simulator only)
    bool kernel = false;      ///< distributed loss by the kernel between network namespaces (root)
    int threads = 0;          ///< simulator workers; 0: one per core
    std::string resultsDir;   ///< default DATA/docs/results
    std::string runsDir;      ///< distributed run directories; default runs/bench-noise
    std::vector<int> problems = {3, 5, 20};  ///< a subset of the problems of Tables 5-7
};
/// `swarm bench noise`: Table 4's conditions on problems 3, 5, 20 (Tables 5-7), simulated and distributed.
int runBenchNoise(const BenchNoiseOptions& options);

struct ReplayOptions {
    std::string runDir;
    bool png = false;                   ///< draw the run directory's pictures again
    std::optional<std::string> outDir;  ///< where the pictures go (default: the run directory)
    std::optional<int> webPort;         ///< play the run on the dashboard
    std::string webAddress = "127.0.0.1";
    double speed = 1.0;         ///< times the recorded tick rate
    double holdSeconds = 3600;  ///< how long the last frame stays up
};
/// `swarm replay RUN_DIR`: a recorded run as pictures (--png) or on the dashboard (--web PORT).
int runReplay(const ReplayOptions& options);

}  // namespace swarm::cli
