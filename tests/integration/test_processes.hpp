#pragma once
// What the integration tests need around real processes: spawning `swarm`, waiting with a deadline,
// reading logs and summaries, and looking for leftovers (processes, /dev/shm files) on the whole host.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "swarm/record/run_record.hpp"

namespace swarm_test {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

inline const std::string kBin = SWARM_BIN_DIR;
inline const std::string kSource = SWARM_SOURCE_DIR;

inline fs::path scratch(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("swarm-it-" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

inline std::string readAll(const fs::path& path) {
    std::ifstream in(path);
    std::ostringstream out;
    out << in.rdbuf();
    return out.str();
}

/// How many times `needle` occurs in `text`.
inline std::size_t occurrences(const std::string& text, const std::string& needle) {
    std::size_t n = 0;
    for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) {
        ++n;
    }
    return n;
}

/// The number after "key": in summary.json text, or NaN when it is null or absent.
inline double jsonNumber(const std::string& json, const std::string& key) {
    return swarm::record::summaryNumber(json, key).value_or(std::nan(""));
}

inline long long wallNs() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::system_clock::now().time_since_epoch())
        .count();
}

/// PIDs of processes whose command line contains every one of `words`.
inline std::vector<pid_t> processesWith(const std::vector<std::string>& words) {
    std::vector<pid_t> pids;
    for (const auto& entry : fs::directory_iterator("/proc")) {
        const std::string name = entry.path().filename().string();
        if (name.find_first_not_of("0123456789") != std::string::npos || std::stoi(name) == getpid()) {
            continue;
        }
        std::string cmdline = readAll(entry.path() / "cmdline");
        std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
        bool all = !cmdline.empty();
        for (const auto& w : words) {
            all = all && cmdline.find(w) != std::string::npos;
        }
        if (all) {
            pids.push_back(std::stoi(name));
        }
    }
    return pids;
}

/// The pid of the one process whose command line contains every one of `words`; -1 when there is none, or
/// more than one.
inline pid_t theProcessWith(const std::vector<std::string>& words) {
    const std::vector<pid_t> pids = processesWith(words);
    return pids.size() == 1 ? pids[0] : -1;
}

inline std::set<std::string> sharedMemoryFiles() {
    std::set<std::string> files;
    for (const auto& entry : fs::directory_iterator("/dev/shm")) {
        files.insert(entry.path().filename().string());
    }
    return files;
}

/// Every child spawnProgram started that no waitFor has reaped: killed and reaped when its test ends (a
/// failed ASSERT returns early), so that no process of a test outlives it and holds its DDS domain for the
/// next test.
class ChildReaper : public ::testing::EmptyTestEventListener {
  public:
    static std::set<pid_t>& children() {
        static std::set<pid_t> pids;
        return pids;
    }
    void OnTestEnd(const ::testing::TestInfo&) override {
        for (const pid_t pid : children()) {
            int status = 0;
            if (waitpid(pid, &status, WNOHANG) == 0) {
                kill(pid, SIGKILL);
                waitpid(pid, &status, 0);
            }
        }
        children().clear();
    }
};
inline const bool kChildReaperInstalled = [] {
    ::testing::UnitTest::GetInstance()->listeners().Append(new ChildReaper);  // the listeners own it
    return true;
}();

/// Starts `argv` with its output in `log`, returns its pid.
inline pid_t spawnProgram(std::vector<std::string> argv, const fs::path& log) {
    const pid_t pid = fork();
    if (pid == 0) {
        std::vector<char*> raw;
        for (auto& a : argv)
            raw.push_back(a.data());
        raw.push_back(nullptr);
        const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        dup2(fd, 1);
        dup2(fd, 2);
        execv(raw[0], raw.data());
        _exit(127);
    }
    ChildReaper::children().insert(pid);
    return pid;
}

/// Starts `swarm ARGS...`, returns its pid.
inline pid_t spawnSwarm(const std::vector<std::string>& args, const fs::path& log) {
    std::vector<std::string> argv = {kBin + "/swarm"};
    argv.insert(argv.end(), args.begin(), args.end());
    return spawnProgram(std::move(argv), log);
}

/// Waits for `pid` for at most `limit`; kills it and returns -1 if it does not end.
inline int waitFor(pid_t pid, std::chrono::seconds limit) {
    const auto until = std::chrono::steady_clock::now() + limit;
    int status = 0;
    while (std::chrono::steady_clock::now() < until) {
        if (waitpid(pid, &status, WNOHANG) == pid) {
            ChildReaper::children().erase(pid);
            return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        }
        std::this_thread::sleep_for(50ms);
    }
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    ChildReaper::children().erase(pid);
    return -1;
}

/// Polls `file` until `pattern` appears or `limit` passes; returns the first match.
inline std::optional<std::smatch> waitForLine(const fs::path& file, const std::regex& pattern,
                                              std::chrono::seconds limit, std::string& text) {
    const auto until = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < until) {
        text = readAll(file);
        std::smatch m;
        if (std::regex_search(text, m, pattern)) {
            return m;
        }
        std::this_thread::sleep_for(50ms);
    }
    return std::nullopt;
}

/// Starts `swarm run circle --agents N --domain D --transport T` (150 ticks) into DIR/run and waits until
/// the world announces tick 0. Returns its pid, or -1 with the world's log in `worldLog` when tick 0 was
/// not announced within 60 s.
inline pid_t startCircleRun(const fs::path& dir, int agents, int domain, const std::string& transport,
                            std::string& worldLog, int maxTicks = 150) {
    const pid_t pid =
        spawnSwarm({"run", "circle", "--agents", std::to_string(agents), "--domain", std::to_string(domain),
                    "--transport", transport, "--max-ticks", std::to_string(maxTicks), "--out",
                    (dir / "run").string(), "--quiet", "--max-seconds", "120"},
                   dir / "swarm.log");
    if (!waitForLine(dir / "run" / "logs" / "world.log", std::regex("tick 0 in"), std::chrono::seconds(60),
                     worldLog)) {
        kill(pid, SIGTERM);
        waitpid(pid, nullptr, 0);
        return -1;
    }
    return pid;
}

inline std::vector<std::string> netArgs(int domain) {
    return {"--domain",      std::to_string(domain),
            "--qos",         kSource + "/common/dds/swarm_qos.xml",
            "--max-seconds", "120"};
}

inline std::vector<std::string> join(std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

}  // namespace swarm_test
