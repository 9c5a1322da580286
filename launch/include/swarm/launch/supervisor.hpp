#pragma once
/// Starts the processes of a distributed run as children, watches them, forwards a stop request, and
/// always cleans up: every child is reaped (SIGKILL after a grace period), a child that outlives the
/// supervisor gets SIGTERM from the kernel (PR_SET_PDEATHSIG), and shared-memory files the children
/// created are removed.

#include <sys/types.h>

#include <set>
#include <string>
#include <vector>

#include "swarm/core/result.hpp"

namespace swarm::launch {

class Supervisor {
  public:
    struct Child {
        std::string name;
        pid_t pid = -1;
        bool running = false;
        int status = 0;  ///< exit code, or 128 + signal
        int signal = 0;  ///< the signal that ended it; 0 when it exited
    };

    /// Children start in `workDir` (a clean folder: Fast DDS would load a stray XML profile there).
    explicit Supervisor(std::string workDir) : workDir_(std::move(workDir)) {}
    ~Supervisor();
    Supervisor(const Supervisor&) = delete;
    Supervisor& operator=(const Supervisor&) = delete;

    /// Starts `argv` (argv[0] is the program path); output goes to `logFile`, or ours when empty. With
    /// `netnsPath` (/run/netns/NAME) the child runs in that network namespace; `niceness` > 0 lowers its
    /// CPU priority (nice(2)). A child started again under the same name appends to its log. Returns the
    /// child's index; fails when no process could be made (a program that cannot run ends with status 127).
    core::Result<int> start(const std::string& name, const std::vector<std::string>& argv,
                            const std::string& logFile, const std::string& netnsPath = "", int niceness = 0);
    /// Reaps children that ended; returns the indices of those that ended now.
    std::vector<int> reap();
    /// Notes which /dev/shm files the running children have mapped (call now and then).
    void scanSharedMemory();
    /// SIGTERM (or `signal`) to one running child.
    void signal(int index, int signal);
    /// SIGTERM to all running children, SIGKILL to those still running after `graceMs`; reaps all.
    void stopAll(int graceMs);
    /// Removes the /dev/shm files seen mapped by children, and the port files of `domain`.
    /// Only safe once every child has ended. Returns how many files were removed.
    int removeSharedMemory(int domain);

    const std::vector<Child>& children() const { return children_; }
    bool anyRunning() const;

  private:
    std::string workDir_;
    std::vector<Child> children_;
    std::set<std::string> shmFiles_;
};

/// How a child ended, for a message: "status 3", or "SIGABRT" when a signal ended it.
std::string howItEnded(const Supervisor::Child& child);
/// Whether `child` crashed: a signal of its own making ended it (SIGABRT from a failed assertion, SIGSEGV,
/// SIGBUS, SIGFPE, SIGILL), not one it was sent to stop it.
bool crashed(const Supervisor::Child& child);

/// What a child's log says of its end: the message of its last "[error]" line (spdlog's format); for a
/// child a signal ended, its last line, since a failed assertion or an uncaught exception prints there
/// outside spdlog. "" when the log says nothing.
std::string lastWords(const std::string& logFile, const Supervisor::Child& child);

}  // namespace swarm::launch
