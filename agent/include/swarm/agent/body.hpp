#pragma once
/// Where a robot is, kept outside its process as a real robot's body outlives a crash of its software: an
/// agent started again with its old id takes its robot back from the last beacon it sent, not from a new
/// start (docs/dds.md, "When a process dies"). One fixed-size record rewritten in place each tick with a
/// single pwrite, which a kill cannot cut in two. Pure file I/O: no DDS.

#include <cstdint>
#include <optional>
#include <string>

#include "swarm/core/result.hpp"

namespace swarm::agent {

/// What the robot's last beacon said, and of which run.
struct BodyState {
    std::string runId;
    long long tick = 0;
    double x = 0.0;  ///< cells
    double y = 0.0;
    double vx = 0.0;  ///< the last move, cells
    double vy = 0.0;
    std::uint64_t seq = 0;   ///< the last beacon's sequence number
    double distance = 0.0;   ///< cells moved in the run so far
    int participantId = -1;  ///< the RTPS participant id of the process that wrote it; -1: automatic
};

/// The participant id for a robot's process: `primary`, unless the body shows that a process of this robot
/// died using it; then `spare` (when given). The others still know the dead participant's ports until its
/// lease ends, and Fast DDS's shared memory transport goes on sending to a port that a new process has
/// reopened: the new process would hear nothing (docs/dds.md, "When a process dies").
std::optional<int> participantIdAfter(const std::optional<BodyState>& predecessor, std::optional<int> primary,
                                      std::optional<int> spare);

class BodyFile {
  public:
    /// Opens (creating it and its folder) the body file at `path` for writing.
    static core::Result<BodyFile> open(const std::string& path);
    /// The body at `path`; nullopt when there is none; an error when it is not a body record.
    static core::Result<std::optional<BodyState>> load(const std::string& path);

    BodyFile(BodyFile&& other) noexcept;
    BodyFile& operator=(BodyFile&&) = delete;
    BodyFile(const BodyFile&) = delete;
    ~BodyFile();

    /// Replaces the record; fails when the write did not go through whole.
    core::Status write(const BodyState& body);
    /// Removes the file (the run is over: nothing to take back).
    void remove();

  private:
    BodyFile(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
    int fd_;
    std::string path_;
};

}  // namespace swarm::agent
