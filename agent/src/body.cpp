#include "swarm/agent/body.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <map>

#include "swarm/core/file.hpp"

namespace swarm::agent {

namespace {
constexpr char kFormat[] = "swarm-agent-body 2";
constexpr char kBodyWord[] = "\nbody ";
// Every record has this size, padded with spaces: a shorter one written in place would leave the tail
// of a longer one behind.
constexpr std::size_t kRecordBytes = 512;
constexpr std::size_t kRunIdBytes = 200;  // at most, so that the numbers always fit after it

/// Writes a record's words into a fixed buffer, each number in its shortest form that reads back as
/// itself (std::to_chars: the record is written every tick, and printf's %.17g cost a tenth of an
/// agent's tick).
class RecordText {
  public:
    // More than the longest double or integer to_chars writes.
    static constexpr std::size_t kNumberBytes = 32;

    explicit RecordText(char* begin) : end_(begin) {}
    RecordText& text(const char* s, std::size_t n) {
        std::memcpy(end_, s, n);
        end_ += n;
        return *this;
    }
    template <typename Number>
    RecordText& number(Number v) {
        *end_++ = ' ';
        end_ = std::to_chars(end_, end_ + kNumberBytes, v).ptr;
        return *this;
    }
    char* end() const { return end_; }

  private:
    char* end_;
};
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
    static_assert(sizeof kFormat + sizeof kBodyWord + kRunIdBytes + 8 * (RecordText::kNumberBytes + 1) <
                  kRecordBytes);
    char record[kRecordBytes];
    RecordText out(record);
    out.text(kFormat, sizeof kFormat - 1).text(kBodyWord, sizeof kBodyWord - 1);
    out.text(b.runId.data(), std::min(b.runId.size(), kRunIdBytes));
    out.number(b.tick).number(b.x).number(b.y).number(b.vx).number(b.vy).number(b.seq).number(b.distance);
    out.number(b.participantId).text("\n", 1);
    std::fill(out.end(), record + sizeof record, ' ');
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
