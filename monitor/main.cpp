// swarm-monitor: measures a distributed swarm run and writes its run directory.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>

#include "swarm/app/command_line.hpp"
#include "swarm/app/exit_code.hpp"
#include "swarm/app/impairment_flags.hpp"
#include "swarm/app/process.hpp"
#include "swarm/dds_process/network_flags.hpp"
#include "swarm/monitor/monitor_app.hpp"

int main(int argc, char** argv) {
    CLI::App cli{"swarm-monitor: live metrics, liveness and the run record of a swarm run"};
    swarm::monitor::MonitorOptions options;
    swarm::app::addNetworkFlags(cli, options.network);
    cli.add_option("--out", options.outDir, "Run directory to write");
    cli.add_option("--lost-after-ms", options.lostAfterMs, "Report an agent lost after this long silent")
        ->check(swarm::app::positiveNumber());
    cli.add_option("--dds-chosen-by", options.ddsChosenBy,
                   "Recorded in summary.json: who chose the transport and discovery (auto or flags)")
        ->check(CLI::IsMember({"auto", "flags"}));
    bool quiet = false;
    cli.add_flag("--quiet", quiet, "No progress lines");
    cli.add_option("--max-seconds", options.maxSeconds, "Exit after this long whatever happens")
        ->check(swarm::app::positiveNumber());
    cli.add_option("--web", options.webPort, "Serve the live dashboard on this port")
        ->check(CLI::Range(1, 65535));
    cli.add_option("--web-address", options.webAddress,
                   "Address the dashboard listens on (default 127.0.0.1)");
    cli.add_flag("--resume", options.resume,
                 "Continue the record in --out of a monitor of this run that died, instead of a new one");
    swarm::record::KernelImpairment kernel;
    const auto kernelFlags = swarm::app::addKernelImpairmentFlags(cli, kernel);
    bool netem = false;
    cli.add_flag("--kernel-netem", netem, "Record that the kernel has tc netem");
    if (const auto end = swarm::app::parseCommandLine(cli, argc, argv)) {
        return *end;
    }
    options.progress = !quiet;
    if (std::any_of(kernelFlags.begin(), kernelFlags.end(),
                    [](const CLI::Option* o) { return o->count() > 0; })) {
        kernel.netemInKernel = netem;
        options.kernel = kernel;
    }
    if (auto valid = swarm::dds::validate(options.network); !valid) {
        spdlog::error("{}", valid.error());
        return swarm::app::kExitBadInput;
    }
    swarm::app::installStopHandlers();
    swarm::monitor::MonitorApp app(options);
    return app.run();
}
