#include "swarm/launch/supervisor.hpp"

#include <fcntl.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

#include "swarm/dds/mailbox.hpp"

namespace swarm::launch {

Supervisor::~Supervisor() {
    stopAll(2000);
}

core::Result<int> Supervisor::start(const std::string& name, const std::vector<std::string>& argv,
                                    const std::string& logFile, const std::string& netnsPath, int niceness) {
    std::vector<char*> args;
    for (const std::string& a : argv) {
        args.push_back(const_cast<char*>(a.c_str()));
    }
    args.push_back(nullptr);
    // A child started again (a restarted world) continues its log rather than erasing its predecessor's.
    const bool again =
        std::any_of(children_.begin(), children_.end(), [&](const Child& c) { return c.name == name; });
    const int logFlags = O_WRONLY | O_CREAT | (again ? O_APPEND : O_TRUNC);
    const pid_t parent = getpid();
    const pid_t pid = fork();
    if (pid < 0) {
        return core::Error{"cannot start " + name + ": fork: " + std::strerror(errno)};
    }
    if (pid == 0) {
        // In the child: die with the supervisor, leave the terminal's process group (Ctrl-C reaches
        // only the supervisor, which stops the children in order), run in the clean work folder.
        prctl(PR_SET_PDEATHSIG, SIGTERM);
        if (getppid() != parent) {
            _exit(127);
        }
        setpgid(0, 0);
        ::signal(SIGINT, SIG_DFL);
        ::signal(SIGTERM, SIG_DFL);
        if (chdir(workDir_.c_str()) != 0) {
            _exit(127);
        }
        if (!logFile.empty()) {
            const int fd = open(logFile.c_str(), logFlags, 0644);
            if (fd >= 0) {
                dup2(fd, STDOUT_FILENO);
                dup2(fd, STDERR_FILENO);
                close(fd);
            }
        }
        if (!netnsPath.empty()) {
            const int ns = open(netnsPath.c_str(), O_RDONLY | O_CLOEXEC);
            if (ns < 0 || setns(ns, CLONE_NEWNET) != 0) {
                std::fprintf(stderr, "cannot enter network namespace %s: %s\n", netnsPath.c_str(),
                             std::strerror(errno));
                _exit(127);
            }
            close(ns);
        }
        errno = 0;  // nice() may return -1 on success
        if (niceness > 0 && nice(niceness) == -1 && errno != 0) {
            std::fprintf(stderr, "cannot lower the priority of %s: %s\n", args[0], std::strerror(errno));
        }
        execv(args[0], args.data());
        _exit(127);
    }
    children_.push_back({name, pid, true, 0});
    return static_cast<int>(children_.size()) - 1;
}

std::vector<int> Supervisor::reap() {
    std::vector<int> ended;
    for (std::size_t i = 0; i < children_.size(); ++i) {
        Child& c = children_[i];
        if (!c.running) {
            continue;
        }
        int status = 0;
        if (waitpid(c.pid, &status, WNOHANG) == c.pid) {
            c.running = false;
            c.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
            c.status = c.signal == 0 ? WEXITSTATUS(status) : 128 + c.signal;
            ended.push_back(static_cast<int>(i));
        }
    }
    return ended;
}

void Supervisor::scanSharedMemory() {
    for (const Child& c : children_) {
        if (!c.running) {
            continue;
        }
        std::ifstream maps("/proc/" + std::to_string(c.pid) + "/maps");
        std::string line;
        while (std::getline(maps, line)) {
            const auto at = line.find("/dev/shm/");
            if (at != std::string::npos) {
                std::string path = line.substr(at);
                if (const auto deleted = path.find(" (deleted)"); deleted != std::string::npos) {
                    path.erase(deleted);
                }
                shmFiles_.insert(path);
            }
        }
    }
}

void Supervisor::signal(int index, int sig) {
    Child& c = children_[static_cast<std::size_t>(index)];
    if (c.running) {
        kill(c.pid, sig);
    }
}

bool Supervisor::anyRunning() const {
    for (const Child& c : children_) {
        if (c.running) {
            return true;
        }
    }
    return false;
}

void Supervisor::stopAll(int graceMs) {
    for (std::size_t i = 0; i < children_.size(); ++i) {
        signal(static_cast<int>(i), SIGTERM);
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(graceMs);
    while (anyRunning() && std::chrono::steady_clock::now() < deadline) {
        reap();
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    for (std::size_t i = 0; i < children_.size(); ++i) {
        signal(static_cast<int>(i), SIGKILL);
    }
    while (anyRunning()) {
        reap();
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
}

int Supervisor::removeSharedMemory(int domain) {
    std::set<std::string> doomed = shmFiles_;
    for (const std::string& path : shmFiles_) {
        doomed.insert(path + "_el");  // a port's lock files: exclusive and shared listeners
        doomed.insert(path + "_sl");
        const std::string base = std::filesystem::path(path).filename().string();
        if (base.rfind("fastrtps_port", 0) == 0) {
            doomed.insert("/dev/shm/sem." + base + "_mutex");  // a port's mutex, mapped only briefly
        }
    }
    // Port files are named after RTPS ports: 7400 + 250 * domain + offset, offset < 250.
    const int firstPort = 7400 + 250 * domain;
    const int endPort = firstPort + 250;
    for (int port = firstPort; port < endPort; ++port) {
        doomed.insert("/dev/shm/fastrtps_port" + std::to_string(port));
        doomed.insert("/dev/shm/fastrtps_port" + std::to_string(port) + "_el");
        doomed.insert("/dev/shm/fastrtps_port" + std::to_string(port) + "_sl");
        doomed.insert("/dev/shm/sem.fastrtps_port" + std::to_string(port) + "_mutex");
    }
    // An agent's mailbox is named after its user-data port (dds::mailboxName), which a SIGKILLed agent
    // leaves.
    std::error_code listed;
    for (const auto& entry : std::filesystem::directory_iterator(dds::kMailboxDir, listed)) {
        const std::string file = entry.path().filename().string();
        const auto dash = file.rfind('-');
        if (file.rfind(dds::kMailboxPrefix, 0) != 0 || dash == std::string::npos) {
            continue;
        }
        const int port = std::atoi(file.c_str() + dash + 1);
        if (port >= firstPort && port < endPort) {
            doomed.insert(entry.path().string());
        }
    }
    int removed = 0;
    for (const std::string& path : doomed) {
        std::error_code ec;
        removed += std::filesystem::remove(path, ec) ? 1 : 0;
    }
    shmFiles_.clear();
    return removed;
}

std::string howItEnded(const Supervisor::Child& child) {
    if (child.signal == 0) {
        return "status " + std::to_string(child.status);
    }
    const char* name = sigabbrev_np(child.signal);
    return name != nullptr ? std::string("SIG") + name : "signal " + std::to_string(child.signal);
}

bool crashed(const Supervisor::Child& child) {
    switch (child.signal) {
        case SIGABRT:
        case SIGSEGV:
        case SIGBUS:
        case SIGFPE:
        case SIGILL:
            return true;
        default:
            return false;
    }
}

std::string lastWords(const std::string& logFile, const Supervisor::Child& child) {
    std::ifstream in(logFile);
    std::string line;
    std::string lastError;
    std::string lastLine;
    constexpr std::string_view kMark = "[error] ";
    while (std::getline(in, line)) {
        if (const auto at = line.find(kMark); at != std::string::npos) {
            lastError = line.substr(at + kMark.size());
        }
        if (!line.empty()) {
            lastLine = line;
        }
    }
    return child.signal != 0 ? lastLine : lastError;
}

}  // namespace swarm::launch
