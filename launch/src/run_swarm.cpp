// `swarm run`: a distributed run on this host. World, monitor and the agents (one process per robot, or K
// robots to a process) as separate processes talking Fast DDS on the run's own domain; this process only
// starts, watches and stops them. What starts is decided by ProcessPlan and what happens when a process ends
// by RunWatch (both pure and unit-tested); here they are wired to the supervisor, the domain lock, the keys
// and the network lab.
#include "swarm/launch/run_swarm.hpp"

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string_view>
#include <thread>

#include "swarm/app/console.hpp"
#include "swarm/app/exit_code.hpp"
#include "swarm/app/process.hpp"
#include "swarm/config/data_dir.hpp"
#include "swarm/launch/domain_lock.hpp"
#include "swarm/launch/process_plan.hpp"
#include "swarm/launch/run_watch.hpp"
#include "swarm/launch/security_kit.hpp"
#include "swarm/launch/supervisor.hpp"
#include "swarm/netlab/netns_lab.hpp"

namespace swarm::launch {
namespace {

namespace fs = std::filesystem;

constexpr int kStopGraceMs = 3000;
constexpr auto kPoll = std::chrono::milliseconds(20);
constexpr auto kSharedMemoryScan = std::chrono::milliseconds(500);

std::string selfDir() {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    return ec ? std::string(".") : exe.parent_path().string();
}

core::Result<int> freeUdpPort() {
    const int s = socket(AF_INET, SOCK_DGRAM, 0);
    if (s < 0) {
        return core::Error{std::string("no UDP socket: ") + std::strerror(errno)};
    }
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    address.sin_port = 0;
    socklen_t length = sizeof address;
    const bool bound = bind(s, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0 &&
                       getsockname(s, reinterpret_cast<sockaddr*>(&address), &length) == 0;
    const int error = errno;
    close(s);
    if (!bound) {
        return core::Error{std::string("no free UDP port on the loopback: ") + std::strerror(error)};
    }
    return static_cast<int>(ntohs(address.sin_port));
}

std::string defaultRunDir(const std::string& name) {
    const std::time_t now = std::time(nullptr);
    char stamp[32];
    std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
    return (fs::path("runs") / (name + "-" + stamp)).string();
}

/// The domain ids the run's participant ids span, the one asked for or the first free ones.
core::Status leaseDomains(const RunOptions& options, const ParticipantIds& ids, DomainLease& lease) {
    const int spanned = ids.domainsSpanned();
    if (!options.domain) {
        if (lease.lockAnyFree(spanned, getpid())) {
            return {};
        }
        return core::Error{"no free DDS domain id (1.." + std::to_string(dds::kMaxDomainId) +
                           ") on this host"};
    }
    if (lease.lock(*options.domain, spanned)) {
        return {};
    }
    return core::Error{"DDS domain " + std::to_string(*options.domain) +
                       (spanned > 1 ? " (and the next " + std::to_string(spanned - 1) + ")" : "") +
                       " is in use by another swarm run on this host, or beyond " +
                       std::to_string(dds::kMaxDomainId)};
}

/// RUN_DIR/logs, a secured run's keys in RUN_DIR/keys, and the three programs beside this one.
core::Status prepareRun(const RunOptions& options, const ParticipantIds& ids, const RunPlacement& at) {
    std::error_code ec;
    fs::create_directories(fs::path(at.runDir) / "logs", ec);
    if (ec) {
        return core::Error{at.runDir + ": cannot create the run directory: " + ec.message()};
    }
    if (at.keysDir) {
        std::vector<std::string> identities = {"world", "monitor"};
        for (int i = 0; i < ids.agents; ++i) {
            identities.push_back("agent-" + std::to_string(i));  // one per process: ProcessPlan::agent
        }
        if (auto made = makeSecurityKit(*at.keysDir, at.network.domain, identities); !made) {
            return made;
        }
        app::tell(
            "swarm run: DDS Security: a certificate authority for this run and " +
            std::to_string(identities.size()) + " certificates in " + *at.keysDir + " (" +
            (options.keepKeys ? "kept after the run" : "removed after the run; --keep-keys keeps them") +
            ")");
    }
    for (const char* program : {"swarm-world", "swarm-agent", "swarm-monitor"}) {
        if (!fs::exists(fs::path(at.binDir) / program)) {
            return core::Error{(fs::path(at.binDir) / program).string() + " is missing: build all targets"};
        }
    }
    return {};
}

/// With --netns: the lab (made before any process starts, removed after the last has ended; namespaces
/// left by a run that was SIGKILLed go first) and each process's host in it.
core::Status placeInLab(const ParticipantIds& ids, netlab::NetnsLab& lab, RunPlacement& at) {
    netlab::NetnsLab::removeStale();
    const auto capacity = netlab::NetnsLab::ensureNeighbourCapacity(ids.count() + 1);  // + the bridge's
    if (!capacity) {
        return core::Error{capacity.error()};
    }
    if (!capacity.value().empty()) {
        app::tell("swarm run: " + capacity.value());
    }
    at.kernel.netemInKernel = netlab::NetnsLab::kernelHasNetem();
    if (auto made = netlab::NetnsLab::create(lab, {"world", "monitor"}, ids.agents, at.kernel); !made) {
        return made;
    }
    constexpr int kWorldHost = 0;
    constexpr int kMonitorHost = 1;
    at.worldHost = {lab.infrastructurePath(kWorldHost), lab.infrastructureAddress(kWorldHost)};
    at.monitorHost = {lab.infrastructurePath(kMonitorHost), lab.infrastructureAddress(kMonitorHost)};
    for (int i = 0; i < ids.agents; ++i) {
        at.agentHosts.push_back({lab.agentPath(i), lab.agentAddress(i)});
    }
    return {};
}

void announce(const config::ScenarioSpec& spec, const RunOptions& options, const RunPlacement& at) {
    const int processes = agentProcessCount(spec.agents, options.robotsPerProcess);
    const std::string agents = options.robotsPerProcess > 1
                                   ? std::to_string(spec.agents) + " robots in " + std::to_string(processes) +
                                         " agent processes (" + std::to_string(options.robotsPerProcess) +
                                         " to a process, grouped by where they start)"
                                   : std::to_string(spec.agents) + " agent processes";
    app::tell("swarm run: " + spec.name + ": " + agents + " + world + monitor on DDS domain " +
              std::to_string(at.network.domain) + " (" + at.choice.describe() + "), run directory " +
              at.runDir);
    if (options.netns) {
        char line[512];
        std::snprintf(line, sizeof line,
                      "swarm run: every process in its own network namespace on one bridge (10.77.0.0/16); "
                      "between agent hosts the kernel drops %.1f %% of packets (iptables) and delays them "
                      "%.1f ms ± %.1f ms (%s); tc netem is %s in this kernel",
                      100.0 * at.kernel.lossProbability, at.kernel.delayMs, at.kernel.jitterMs,
                      at.kernel.delays() ? "swarm-netdelay, NFQUEUE" : "no delayer",
                      at.kernel.netemInKernel ? "available" : "absent");
        app::tell(line);
    }
}

core::Result<int> start(Supervisor& supervisor, const ProcessSpec& process) {
    return supervisor.start(process.name, process.argv, process.logFile, process.netnsPath, process.niceness);
}

/// The run's processes as the supervisor knows them.
struct Children {
    int server = -1;  ///< the discovery server, when the run has one
    int world = -1;
    int monitor = -1;
    int delayer = -1;
    Role roleOf(int index) const {
        return index == world     ? Role::World
               : index == monitor ? Role::Monitor
               : index == delayer ? Role::Delayer
               : index == server  ? Role::DiscoveryServer
                                  : Role::Agent;
    }
};

/// The discovery server on `serverPort` when there is one (on the world's host: it is there from the start
/// to the end of the run), world, monitor, agents (a stop request while hundreds start does not wait for the
/// last), delayer. Fails at the first process that could not be started (those before it run on, for
/// finish() to stop).
core::Status startAll(Supervisor& supervisor, const ProcessPlan& plan, const RunOptions& options,
                      const netlab::NetnsLab& lab, std::optional<int> serverPort, Children& children) {
    if (serverPort) {
        auto server = start(supervisor, plan.discoveryServer(*serverPort));
        if (!server) {
            return core::Error{server.error()};
        }
        children.server = server.value();
    }
    auto world = start(supervisor, plan.world());
    if (!world) {
        return core::Error{world.error()};
    }
    children.world = world.value();
    auto monitor = start(supervisor, plan.monitor());
    if (!monitor) {
        return core::Error{monitor.error()};
    }
    children.monitor = monitor.value();
    for (int i = 0; i < plan.ids().agents && !app::stopRequested(); ++i) {
        if (auto agent = start(supervisor, plan.agent(i)); !agent) {
            return core::Error{agent.error()};
        }
        if (options.secure) {
            std::this_thread::sleep_for(std::chrono::milliseconds(kSecureAgentStaggerMs));
        }
    }
    if (const auto delayer = plan.delayer(lab.agentPaths())) {
        auto started = start(supervisor, *delayer);
        if (!started) {
            return core::Error{started.error()};
        }
        children.delayer = started.value();
    }
    return {};
}

/// SIGTERM to the monitor, which writes what it has, and a short wait for it.
void stopMonitor(Supervisor& supervisor, int monitor) {
    app::tell("swarm run: stopping (the monitor writes what it has)");
    supervisor.signal(monitor, SIGTERM);
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(kStopGraceMs);
    while (supervisor.children()[static_cast<std::size_t>(monitor)].running &&
           std::chrono::steady_clock::now() < until) {
        supervisor.reap();
        std::this_thread::sleep_for(kPoll);
    }
}

/// Starts `process` again in place of the one at `index`; false (said) when it could not be started.
bool restart(Supervisor& supervisor, const ProcessSpec& process, int& index) {
    auto started = start(supervisor, process);
    if (!started) {
        app::complain("swarm run: " + started.error());
        return false;
    }
    index = started.value();
    return true;
}

/// Watches until the run ends (the monitor wrote the record, a stop request, a process the run cannot
/// do without gone, a deadline); restarts the monitor and the world as RunWatch says. Returns the exit code.
int watch(Supervisor& supervisor, const ProcessPlan& plan, Children& children, double maxSeconds) {
    RunWatch run(std::chrono::steady_clock::now(), std::chrono::duration<double>(maxSeconds));
    auto lastScan = std::chrono::steady_clock::now() - kSharedMemoryScan;
    for (Step step = Step::Continue; step != Step::End;) {
        for (const int index : supervisor.reap()) {
            const Supervisor::Child& child = supervisor.children()[static_cast<std::size_t>(index)];
            step = run.ended(children.roleOf(index), child.status, app::stopRequested(),
                             std::chrono::steady_clock::now());
            if (children.roleOf(index) == Role::Agent && crashed(child)) {
                // The monitor reports its robots lost, or the world that they never joined; neither says why.
                app::complain("swarm run: " + child.name + " crashed (" + howItEnded(child) +
                              "): " + lastWords(plan.logPath(child.name), child));
            }
            if (step == Step::RestartMonitor) {
                app::tell("swarm run: the monitor died (" + howItEnded(child) +
                          "); restarting it, it continues the record");
                if (!restart(supervisor, plan.monitor(run.monitorRestarts()), children.monitor)) {
                    return app::kExitFailure;
                }
            } else if (step == Step::RestartWorld) {
                app::tell("swarm run: the world died (" + howItEnded(child) +
                          "); restarting it, it resumes the run");
                if (!restart(supervisor, plan.world(run.worldRestarts()), children.world)) {
                    return app::kExitFailure;
                }
            } else if (step == Step::End) {
                break;
            }
        }
        if (step != Step::End && app::stopRequested()) {
            stopMonitor(supervisor, children.monitor);
            return app::kExitFailure;
        }
        if (step != Step::End) {
            step = run.tick(std::chrono::steady_clock::now());
        }
        // Only shared memory leaves files in /dev/shm; reading every child's maps cost the host 2 % of its
        // CPU at 100 agents.
        if (plan.placement().network.transport == dds::Transport::Shm &&
            std::chrono::steady_clock::now() - lastScan > kSharedMemoryScan) {
            lastScan = std::chrono::steady_clock::now();
            supervisor.scanSharedMemory();
        }
        std::this_thread::sleep_for(kPoll);
    }
    if (!run.why().empty()) {
        app::complain("swarm run: " + run.why());
    }
    return run.exitCode();
}

/// Stops what still runs (the world first: it tells the agents the run is over, so they leave DDS
/// cleanly) and removes what the run left: shared memory, keys, namespaces. Returns the exit code.
int finish(Supervisor& supervisor, const ProcessPlan& plan, const Children& children,
           const RunOptions& options, netlab::NetnsLab& lab, int exitCode) {
    const RunPlacement& at = plan.placement();
    if (children.world >= 0) {
        supervisor.signal(children.world, SIGTERM);
    }
    supervisor.stopAll(kStopGraceMs);
    if (children.world < 0) {
        exitCode = app::kExitFailure;
    } else if (const Supervisor::Child& w = supervisor.children()[static_cast<std::size_t>(children.world)];
               w.status != 0) {
        const std::string why = lastWords(plan.logPath("world"), w);
        app::complain("swarm run: the world ended with " + howItEnded(w) + ": " +
                      (why.empty() ? "see " + plan.logPath("world") : why));
        exitCode = app::kExitFailure;
    }
    // Also after UDP runs: the discovery server uses shared memory of its own.
    for (int d = at.network.domain; d < at.network.domain + plan.ids().domainsSpanned(); ++d) {
        supervisor.removeSharedMemory(d);
    }
    if (at.keysDir && !options.keepKeys) {
        std::error_code ec;
        fs::remove_all(*at.keysDir, ec);
    }
    if (options.netns && lab.tearDown() != 0) {
        app::complain("swarm run: some network namespaces could not be deleted (ip netns list)");
        exitCode = app::kExitFailure;
    }
    app::tell(std::string("swarm run: ") + (exitCode == app::kExitOk ? "done" : "stopped") +
              "; run directory " + at.runDir);
    return exitCode;
}

/// Starts the run's processes (the discovery server first, when there is one), watches them to the end and
/// cleans up. Returns the exit code.
int superviseRun(const RunOptions& options, const config::ScenarioSpec& spec, RunPlacement& at,
                 netlab::NetnsLab& lab) {
    app::installStopHandlers();
    // A closed output pipe (`swarm run ... | head`) must not kill us before we clean up; the children
    // inherit the setting, so the monitor's progress lines cannot kill it either.
    std::signal(SIGPIPE, SIG_IGN);
    Supervisor supervisor((fs::path(at.runDir) / "logs").string());
    std::optional<int> serverPort;
    core::Status placed;
    if (at.choice.discoveryServer) {
        if (auto port = freeUdpPort(); port) {
            serverPort = port.value();
            at.discoveryServer = at.worldHost.address + ":" + std::to_string(*serverPort);
        } else {
            placed = core::Error{std::string("cannot place ") + kDiscoveryServerBinary + ": " + port.error()};
        }
    }
    const ProcessPlan plan(options, spec, at);
    Children children;
    announce(spec, options, at);
    int exitCode = app::kExitFailure;
    if (!placed) {
        app::complain("swarm run: " + placed.error());
    } else if (auto started = startAll(supervisor, plan, options, lab, serverPort, children); !started) {
        app::complain("swarm run: " + started.error());
    } else {
        exitCode = watch(supervisor, plan, children, options.maxSeconds);
    }
    return finish(supervisor, plan, children, options, lab, exitCode);
}

}  // namespace

int runSwarm(const RunOptions& options) {
    const std::string scenarioPath = fs::absolute(config::resolveScenarioPath(options.scenario)).string();
    const auto loaded = config::loadScenario(scenarioPath, options.overrides);
    if (!loaded) {
        app::complain(loaded.error());
        return app::kExitBadInput;
    }
    const config::ScenarioSpec& spec = loaded.value();
    const auto choice = checkRun(options, spec);
    if (!choice) {
        app::complain("swarm run " + options.scenario + ": " + choice.error());
        return app::kExitBadInput;
    }
    if (options.netns) {
        if (const std::string why = netlab::NetnsLab::unavailableReason(); !why.empty()) {
            app::complain("swarm run --netns " + why);
            return app::kExitBadInput;
        }
    }
    const ParticipantIds ids{agentProcessCount(spec.agents, options.robotsPerProcess)};
    DomainLease domains;
    if (auto leased = leaseDomains(options, ids, domains); !leased) {
        app::complain(leased.error());
        return options.domain ? app::kExitBadInput : app::kExitFailure;
    }

    RunPlacement at;
    at.binDir = selfDir();
    at.scenarioPath = scenarioPath;
    at.runDir = fs::absolute(options.outDir.value_or(defaultRunDir(spec.name))).string();
    at.network = options.network;
    at.network.domain = domains.first();
    at.network.transport = choice.value().transport;
    at.network.mailboxes = choice.value().mailboxes ? dds::Mailboxes::Post : dds::Mailboxes::None;
    at.network.qosFile = fs::absolute(at.network.qosFile).string();  // the children run in logs/
    // Every process is told the run's id: only this run's world is believed (dds::WorldSource).
    at.network.runId =
        "run-d" + std::to_string(at.network.domain) + "-" + std::to_string(app::wallClockNs() / 1'000'000);
    at.choice = choice.value();
    at.kernel = options.kernel;
    if (options.secure) {
        at.keysDir = (fs::path(at.runDir) / "keys").string();
    }
    if (auto prepared = prepareRun(options, ids, at); !prepared) {
        app::complain(prepared.error());
        return app::kExitFailure;
    }
    netlab::NetnsLab lab;  // outlives the supervisor below
    if (options.netns) {
        if (auto placed = placeInLab(ids, lab, at); !placed) {
            app::complain(placed.error());
            return app::kExitFailure;
        }
    }

    return superviseRun(options, spec, at, lab);
}

}  // namespace swarm::launch
