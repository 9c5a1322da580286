#include "swarm/agent/body.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>

#include "swarm/core/file.hpp"

namespace swarm::agent {

namespace {
constexpr const char* kFormat = "swarm-agent-body 2";
// Every record has this size, padded with spaces: a shorter one written in place would leave the tail
// of a longer one behind.
constexpr std::size_t kRecordBytes = 512;
}  // namespace

core::Result<BodyFile> BodyFile::open(const std::string& path) {
    std::error_code ec;
    std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) {
        return core::Error{path + ": cannot create the robot's body file"};
    }
    return BodyFile(fd, path);
}

BodyFile::BodyFile(BodyFile&& other) noexcept : fd_(other.fd_), path_(std::move(other.path_)) {
    other.fd_ = -1;
}

BodyFile::~BodyFile() {
    if (fd_ >= 0) {
        ::close(fd_);
    }
}

core::Status BodyFile::write(const BodyState& b) {
    char record[kRecordBytes];
    const int n =
        std::snprintf(record, sizeof record, "%s\nbody %.200s %lld %.17g %.17g %.17g %.17g %llu %.17g %d\n",
                      kFormat, b.runId.c_str(), b.tick, b.x, b.y, b.vx, b.vy,
                      static_cast<unsigned long long>(b.seq), b.distance, b.participantId);
    if (n < 0 || static_cast<std::size_t>(n) >= sizeof record) {
        return core::Error{path_ + ": the body record does not fit"};
    }
    std::fill(record + n, record + sizeof record, ' ');
    if (::pwrite(fd_, record, sizeof record, 0) != static_cast<ssize_t>(sizeof record)) {
        return core::Error{path_ + ": write failed"};
    }
    return {};
}

void BodyFile::remove() {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
}

std::optional<int> participantIdAfter(const std::optional<BodyState>& predecessor, std::optional<int> primary,
                                      std::optional<int> spare) {
    const bool primaryDied = predecessor && primary && predecessor->participantId == *primary;
    return primaryDied && spare ? spare : primary;
}

core::Result<std::optional<BodyState>> BodyFile::load(const std::string& path) {
    BodyState b;
    const std::map<std::string, core::ValueReader> readers = {
        {"body",
         [&b](std::istream& in) {
             return static_cast<bool>(in >> b.runId >> b.tick >> b.x >> b.y >> b.vx >> b.vy >> b.seq >>
                                      b.distance >> b.participantId);
         }},
        {"", [](std::istream&) { return true; }},  // the padding after the record
    };
    const auto present = core::readStateFile(path, kFormat, "a robot's body record", readers);
    if (!present || !present.value()) {
        return present ? core::Result<std::optional<BodyState>>(std::nullopt) : core::Error{present.error()};
    }
    if (b.runId.empty()) {
        return core::Error{path + ": not a robot's body record (no body line)"};
    }
    return std::optional<BodyState>(b);
}

}  // namespace swarm::agent
