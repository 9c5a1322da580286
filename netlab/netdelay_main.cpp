// swarm-netdelay: kernel-level packet delay for `swarm run --netns` and `swarm impair` (containers), on
// kernels without tc netem. iptables sends the packets to NFQUEUE in each agent namespace; this process
// holds each one for a delay drawn from the link model's latency law and then lets it through
// (docs/network.md). One process can serve every namespace: a netlink socket belongs to the namespace
// it was opened in.
#include <arpa/inet.h>
#include <fcntl.h>
#include <libnetfilter_queue/libnetfilter_queue.h>
#include <linux/netfilter.h>
#include <poll.h>
#include <sched.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <string>
#include <vector>

#include "swarm/app/command_line.hpp"
#include "swarm/app/exit_code.hpp"
#include "swarm/app/impairment_flags.hpp"
#include "swarm/app/process.hpp"
#include "swarm/netlab/delay_line.hpp"

namespace {

long long monotonicNs() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

struct Queue {
    nfq_handle* handle = nullptr;
    nfq_q_handle* queue = nullptr;
    int fd = -1;
};

struct Context {
    swarm::netlab::DelayLine* line = nullptr;
    int index = 0;
};

int onPacket(nfq_q_handle* /*queue*/, nfgenmsg* /*message*/, nfq_data* packet, void* data) {
    const auto* context = static_cast<Context*>(data);
    if (const nfqnl_msg_packet_hdr* header = nfq_get_msg_packet_hdr(packet)) {
        context->line->hold(context->index, ntohl(header->packet_id), monotonicNs());
    }
    return 0;
}

/// Opens queue `number` inside the namespace at `netnsPath` (empty: our own, entered without setns,
/// which a container with NET_ADMIN but no SYS_ADMIN may not call); the caller's namespace is restored.
bool openQueue(const std::string& netnsPath, int number, Context* context, Queue& out, int ownNamespace) {
    if (!netnsPath.empty()) {
        const int target = open(netnsPath.c_str(), O_RDONLY | O_CLOEXEC);
        if (target < 0 || setns(target, CLONE_NEWNET) != 0) {
            spdlog::error("swarm-netdelay: cannot enter {}: {}", netnsPath, std::strerror(errno));
            return false;
        }
        close(target);
    }
    out.handle = nfq_open();
    bool ok = out.handle != nullptr && nfq_bind_pf(out.handle, AF_INET) >= 0;
    if (ok) {
        out.queue = nfq_create_queue(out.handle, static_cast<std::uint16_t>(number), &onPacket, context);
        ok = out.queue != nullptr && nfq_set_mode(out.queue, NFQNL_COPY_META, 0) >= 0;
    }
    if (ok) {
        // Room for a burst: 0.5 s of a busy neighbourhood's beacons and discovery traffic.
        nfq_set_queue_maxlen(out.queue, 8192);
        nfnl_rcvbufsiz(nfq_nfnlh(out.handle), 4U << 20U);
        out.fd = nfq_fd(out.handle);
    }
    if (!ok) {
        spdlog::error("swarm-netdelay: cannot open NFQUEUE {} in {} (root, nfnetlink_queue?)", number,
                      netnsPath.empty() ? "this namespace" : netnsPath);
    }
    if (!netnsPath.empty()) {
        setns(ownNamespace, CLONE_NEWNET);
    }
    return ok;
}

/// Takes the queued packets into the delay line and accepts each when it is due, until a stop request or
/// `endNs`; then accepts what is left. Returns the queue overflows (packets the kernel or our socket lost).
std::uint64_t serveQueues(swarm::netlab::DelayLine& line, std::vector<Queue>& queues,
                          std::vector<pollfd>& polls, long long endNs) {
    const auto accept = [&](const swarm::netlab::DelayLine::Packet& p) {
        nfq_set_verdict(queues[static_cast<std::size_t>(p.queue)].queue, p.id, NF_ACCEPT, 0, nullptr);
    };
    std::uint64_t overflows = 0;  // the kernel's queue or our socket buffer was full: packets lost
    char buffer[65536];
    while (!swarm::app::stopRequested() && monotonicNs() < endNs) {
        const auto due = line.nextDueNs();
        const long long waitNs = due ? std::max(0LL, *due - monotonicNs()) : 100'000'000LL;
        const timespec timeout{static_cast<time_t>(waitNs / 1'000'000'000),
                               static_cast<long>(waitNs % 1'000'000'000)};
        if (ppoll(polls.data(), polls.size(), &timeout, nullptr) > 0) {
            for (std::size_t i = 0; i < polls.size(); ++i) {
                if ((polls[i].revents & POLLIN) == 0) {
                    continue;
                }
                ssize_t n = 0;
                while ((n = recv(queues[i].fd, buffer, sizeof buffer, MSG_DONTWAIT)) > 0) {
                    nfq_handle_packet(queues[i].handle, buffer, static_cast<int>(n));
                }
                if (n < 0 && errno == ENOBUFS) {
                    ++overflows;
                }
            }
        }
        line.releaseDue(monotonicNs(), accept);
    }
    line.releaseAll(accept);
    return overflows;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App cli{"swarm-netdelay: hold queued packets for a latency, then accept them"};
    std::vector<std::string> namespaces;
    int queueNumber = 0;
    double delayMs = 0;
    double jitterMs = 0;
    std::uint64_t seed = 1;
    double maxSeconds = 3600;
    cli.add_option("--netns", namespaces,
                   "Network namespace paths (/run/netns/NAME) to serve (default: this process's)");
    cli.add_option("--queue", queueNumber, "NFQUEUE number")->check(CLI::Range(0, 65535));
    cli.add_option_function<std::string>(
        "--delay", [&](const std::string& v) { delayMs = swarm::app::parseMilliseconds(v); },
        "Delay, e.g. 100ms");
    cli.add_option_function<std::string>(
        "--jitter", [&](const std::string& v) { jitterMs = swarm::app::parseMilliseconds(v); },
        "Jitter (standard deviation), e.g. 20ms");
    cli.add_option("--seed", seed, "Random seed of the delays")->check(swarm::app::wholeNumber());
    cli.add_option("--max-seconds", maxSeconds, "Stop after this long")->check(swarm::app::positiveNumber());
    if (const auto end = swarm::app::parseCommandLine(cli, argc, argv)) {
        return *end;
    }

    swarm::app::installStopHandlers();
    if (namespaces.empty()) {
        namespaces.emplace_back();  // our own
    }
    swarm::netlab::DelayLine line(delayMs, jitterMs, seed);
    const int own = open("/proc/self/ns/net", O_RDONLY | O_CLOEXEC);
    std::vector<Context> contexts(namespaces.size());
    std::vector<Queue> queues(namespaces.size());
    std::vector<pollfd> polls;
    for (std::size_t i = 0; i < namespaces.size(); ++i) {
        contexts[i] = {&line, static_cast<int>(i)};
        if (!openQueue(namespaces[i], queueNumber, &contexts[i], queues[i], own)) {
            return swarm::app::kExitFailure;
        }
        polls.push_back({queues[i].fd, POLLIN, 0});
    }
    spdlog::info("swarm-netdelay: {} namespaces, queue {}, delay {:.1f} ms, jitter {:.1f} ms",
                 namespaces.size(), queueNumber, delayMs, jitterMs);

    const std::uint64_t overflows =
        serveQueues(line, queues, polls, monotonicNs() + static_cast<long long>(maxSeconds * 1e9));
    spdlog::info("swarm-netdelay: delayed {} packets, mean {:.1f} ms, {} queue overflows", line.packets(),
                 line.packets() > 0 ? line.delaySumMs() / static_cast<double>(line.packets()) : 0.0,
                 overflows);
    for (Queue& q : queues) {
        nfq_destroy_queue(q.queue);
        nfq_close(q.handle);
    }
    close(own);
    return swarm::app::kExitOk;
}
