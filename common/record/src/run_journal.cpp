#include "swarm/record/run_journal.hpp"

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "record_files.hpp"
#include "swarm/core/file.hpp"
#include "swarm/core/pgm.hpp"

namespace swarm::record {
namespace {

namespace fs = std::filesystem;

constexpr const char* kMetrics = "metrics.csv";
constexpr const char* kPositions = "positions.bin";
constexpr const char* kAreaIndex = "areas.csv";
constexpr const char* kEvents = "events.log";

/// `text` up to and including its last newline: a line a kill cut off is not part of the record.
std::string wholeLines(const std::string& text) {
    const auto end = text.rfind('\n');
    return end == std::string::npos ? std::string() : text.substr(0, end + 1);
}

}  // namespace

core::Result<RunJournal> RunJournal::create(const std::string& dir) {
    if (auto made = makeRunDirectory(dir); !made) {
        return core::Error{made.error()};
    }
    // Files appended on first use must not keep an earlier record's content.
    std::error_code ec;
    for (const char* name : {kPositions, kAreaIndex, kEvents}) {
        fs::remove(fs::path(dir) / name, ec);
    }
    RunJournal journal(dir);
    if (auto r = journal.append(journal.metrics_, kMetrics, metricsCsvHeader() + "\n"); !r) {
        return core::Error{r.error()};
    }
    return journal;
}

core::Result<RunJournal> RunJournal::resume(const std::string& dir, RunRecord& prefix) {
    const auto read = [&](const std::string& name) -> std::optional<std::string> {
        const fs::path path = fs::path(dir) / name;
        if (!fs::exists(path)) {
            return std::nullopt;
        }
        auto text = core::readInputFile(path.string(), name);
        return text ? std::optional<std::string>(std::move(text).value()) : std::nullopt;
    };
    const auto where = [&](const char* name) { return (fs::path(dir) / name).string(); };
    prefix.series.clear();
    prefix.frames.clear();
    prefix.areas.clear();
    prefix.events.clear();
    if (const auto metrics = read(kMetrics)) {
        auto series = files::parseMetrics(wholeLines(*metrics), where(kMetrics));
        if (!series) {
            return core::Error{"cannot continue the record: " + series.error()};
        }
        prefix.series = std::move(series).value();
    }
    if (const auto positions = read(kPositions); positions && !prefix.series.empty()) {
        const std::size_t whole = positions->size() - positions->size() % kPositionRecordBytes;
        auto frames = files::parsePositions(positions->substr(0, whole), where(kPositions));
        if (!frames) {
            return core::Error{"cannot continue the record: " + frames.error()};
        }
        // A frame is written before its metrics row: frames past the last row were cut off by the kill.
        for (Frame& f : frames.value()) {
            if (f.tick <= prefix.series.back().tick) {
                prefix.frames.push_back(std::move(f));
            }
        }
    }
    if (const auto index = read(kAreaIndex)) {
        auto areas = files::parseAreas(wholeLines(*index), read, dir);
        if (!areas) {
            return core::Error{"cannot continue the record: " + areas.error()};
        }
        prefix.areas = std::move(areas).value();
    }
    if (const auto events = read(kEvents)) {
        std::istringstream lines(wholeLines(*events));
        for (std::string line; std::getline(lines, line);) {
            prefix.events.push_back(line);
        }
    }

    auto journal = create(dir);
    if (!journal) {
        return journal;
    }
    RunJournal& j = journal.value();
    for (const Frame& f : prefix.frames) {
        if (auto r = j.appendFrame(f); !r) {
            return core::Error{r.error()};
        }
    }
    for (const TickSample& sample : prefix.series) {
        if (auto r = j.appendSample(sample); !r) {
            return core::Error{r.error()};
        }
    }
    for (const AreaVersion& a : prefix.areas) {
        if (auto r = j.appendArea(a); !r) {
            return core::Error{r.error()};
        }
    }
    for (const std::string& line : prefix.events) {
        if (auto r = j.appendEvent(line); !r) {
            return core::Error{r.error()};
        }
    }
    if (auto r = j.flush(); !r) {
        return core::Error{r.error()};
    }
    return journal;
}

core::Status RunJournal::appendFrame(const Frame& frame) {
    std::string bytes;
    for (const RobotState& r : frame.robots) {
        files::appendPositionRecord(bytes, frame.tick, r);
    }
    return append(positions_, kPositions, bytes);
}

core::Status RunJournal::appendSample(const TickSample& sample) {
    return append(metrics_, kMetrics, metricsCsvRow(sample) + "\n");
}

core::Status RunJournal::appendArea(const AreaVersion& area) {
    std::error_code ec;
    fs::create_directories(fs::path(dir_) / "areas", ec);
    const std::string file = "areas/v" + std::to_string(area.version) + ".pgm";
    if (auto w = core::savePgm(area.grid, (fs::path(dir_) / file).string()); !w) {
        return w;
    }
    const std::string header = areas_ ? "" : "tick,version,file\n";
    return append(
        areas_, kAreaIndex,
        header + std::to_string(area.tick) + ',' + std::to_string(area.version) + ',' + file + '\n');
}

core::Status RunJournal::appendEvent(const std::string& line) {
    return append(events_, kEvents, line + "\n");
}

core::Status RunJournal::flush() {
    for (File* f : {&metrics_, &positions_, &areas_, &events_}) {
        if (*f && std::fflush(f->get()) != 0) {
            return core::Error{dir_ + ": the record could not be written (disk full?)"};
        }
    }
    return {};
}

core::Status RunJournal::append(File& file, const char* name, const std::string& bytes) {
    const std::string path = (fs::path(dir_) / name).string();
    if (!file) {
        file.reset(std::fopen(path.c_str(), "wb"));
        if (!file) {
            return core::Error{path + ": cannot create it"};
        }
    }
    if (std::fwrite(bytes.data(), 1, bytes.size(), file.get()) != bytes.size()) {
        return core::Error{path + ": write failed"};
    }
    return {};
}

core::Status makeRunDirectory(const std::string& dir) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) {
        return core::Error{dir + ": cannot create the run directory: " + ec.message()};
    }
    return {};
}

}  // namespace swarm::record
