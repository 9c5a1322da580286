#pragma once
/// The `swarm bench` commands: the paper's tables re-run in the simulator, and as real processes where
/// asked. Each returns the exit code (app::ExitCode).

#include <string>
#include <vector>

namespace swarm::bench {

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

}  // namespace swarm::bench
