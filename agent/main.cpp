// swarm-agent: one robot, or several sharing a process, of a distributed swarm run (normally started by
// `swarm run`).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <set>

#include "swarm/agent/agent_app.hpp"
#include "swarm/app/command_line.hpp"
#include "swarm/app/exit_code.hpp"
#include "swarm/app/process.hpp"
#include "swarm/dds/node_key.hpp"
#include "swarm/dds_process/network_flags.hpp"

int main(int argc, char** argv) {
    CLI::App cli{"swarm-agent: a DVF robot as a process (or several robots sharing one), talking DDS"};
    swarm::agent::AgentOptions options;
    swarm::app::addNetworkFlags(cli, options.network);
    auto* idOpt = cli.add_option("--id", options.ids,
                                 "Robot id, or ids (3,17,42) of the robots this process runs (default: ask "
                                 "the world for --robots of them)")
                      ->delimiter(',')
                      ->check(CLI::Range(0u, 1'000'000u));
    cli.add_option("--robots", options.robots, "How many robots to ask the world for, without --id")
        ->check(CLI::Range(1, 1000))
        ->excludes(idOpt);
    cli.add_option("--node", options.node,
                   "The node (host) this process runs on, as the record names it (default: this host's name)")
        ->check([](const std::string& name) {
            return swarm::dds::isNodeName(name) ? "" : "1 to 64 letters, digits, '.', '_' or '-'";
        });
    cli.add_option("--max-seconds", options.maxSeconds, "Exit after this long whatever happens")
        ->check(swarm::app::positiveNumber());
    auto* bodyOpt = cli.add_option("--body-dir", options.bodyDir,
                                   "Folder that keeps where each robot is (agent-ID.body), so that an agent "
                                   "started again with these --id takes them back (default "
                                   "/tmp/swarm-dvf-state/domain-DOMAIN)")
                        ->needs(idOpt);
    cli.add_option(
           "--rejoin-after", options.rejoinAfterSeconds,
           "Join again as a new participant when the world's state has not come after this many seconds")
        ->check(swarm::app::numberFromTo(1, 3600));
    cli.add_option("--spare-participant-id", options.spareParticipantId,
                   "Participant id to take instead of --participant-id when the last process of these robots "
                   "died with it (the others still know that one's ports for a while)")
        ->check(CLI::Range(0, 10000));
    if (const auto end = swarm::app::parseCommandLine(cli, argc, argv)) {
        return *end;
    }
    if (std::set<std::uint32_t>(options.ids.begin(), options.ids.end()).size() != options.ids.size()) {
        spdlog::error("--id: a robot is named twice");
        return swarm::app::kExitBadInput;
    }
    if (options.node.empty()) {
        options.node = swarm::app::hostName();
    }
    if (*idOpt && !*bodyOpt) {
        options.bodyDir = (std::filesystem::temp_directory_path() / "swarm-dvf-state" /
                           ("domain-" + std::to_string(options.network.domain)))
                              .string();
    }
    if (auto valid = swarm::dds::validate(options.network); !valid) {
        spdlog::error("{}", valid.error());
        return swarm::app::kExitBadInput;
    }
    swarm::app::installStopHandlers();
    swarm::agent::AgentApp app(options);
    return app.run();
}
