// swarm-agent: one robot of a distributed swarm run (normally started by `swarm run`).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <filesystem>

#include "swarm/agent/agent_app.hpp"
#include "swarm/app/command_line.hpp"
#include "swarm/app/exit_code.hpp"
#include "swarm/app/network_flags.hpp"
#include "swarm/app/process.hpp"

int main(int argc, char** argv) {
    CLI::App cli{"swarm-agent: one DVF robot as one process, talking DDS"};
    swarm::agent::AgentOptions options;
    swarm::app::addNetworkFlags(cli, options.network);
    std::uint32_t id = 0;
    auto* idOpt = cli.add_option("--id", id, "Robot id (default: ask the world for one)");
    cli.add_option("--max-seconds", options.maxSeconds, "Exit after this long whatever happens")
        ->check(swarm::app::positiveNumber());
    auto* bodyOpt =
        cli.add_option("--body", options.bodyPath,
                       "File that keeps where the robot is, so that an agent started again with this "
                       "--id takes it back (default /tmp/swarm-dvf-state/agent-dDOMAIN-ID.body)")
            ->needs(idOpt);
    cli.add_option(
           "--rejoin-after", options.rejoinAfterSeconds,
           "Join again as a new participant when the world's state has not come after this many seconds")
        ->check(swarm::app::numberFromTo(1, 3600));
    cli.add_option("--spare-participant-id", options.spareParticipantId,
                   "Participant id to take instead of --participant-id when this robot's last process died "
                   "with it (the others still know that one's ports for a while)")
        ->check(CLI::Range(0, 10000));
    if (const auto end = swarm::app::parseCommandLine(cli, argc, argv)) {
        return *end;
    }
    if (*idOpt) {
        options.id = id;
        if (!*bodyOpt) {
            options.bodyPath =
                (std::filesystem::temp_directory_path() / "swarm-dvf-state" /
                 ("agent-d" + std::to_string(options.network.domain) + "-" + std::to_string(id) + ".body"))
                    .string();
        }
    }
    if (auto valid = swarm::dds::validate(options.network); !valid) {
        spdlog::error("{}", valid.error());
        return swarm::app::kExitBadInput;
    }
    swarm::app::installStopHandlers();
    swarm::agent::AgentApp app(options);
    return app.run();
}
