#pragma once
/// A run directory written as the run goes (docs/records.md, "Written as the run goes"): metrics.csv,
/// positions.bin, areas.csv with areas/ and events.log are appended and handed to the kernel after every
/// sample, so that a process killed mid-run leaves its record up to its last sample, and a process that
/// takes over (a restarted monitor) continues it. summary.json and final_positions.csv are written at the
/// end, by writeRunEnd.

#include <cstdio>
#include <memory>
#include <string>

#include "swarm/core/result.hpp"
#include "swarm/record/run_record.hpp"

namespace swarm::record {

class RunJournal {
  public:
    /// Starts an empty record in `dir` (created if needed; files of an earlier record there are replaced).
    /// Fails with a message naming the file that could not be made.
    static core::Result<RunJournal> create(const std::string& dir);
    /// Continues the record in `dir`: what is there up to the last whole sample is kept (a row or record cut
    /// off by a kill is dropped) and returned in `prefix` (series, frames, areas, events); the files are
    /// rewritten to exactly that and appended from there. A directory with no record starts empty.
    static core::Result<RunJournal> resume(const std::string& dir, RunRecord& prefix);

    /// Every robot's state at one tick (positions.bin). A tick's frame goes before its sample: on resume,
    /// a frame past the last metrics row is taken for one a kill cut off.
    core::Status appendFrame(const Frame& frame);
    /// One sampled tick's metrics row.
    core::Status appendSample(const TickSample& sample);
    /// The area from `area.tick` on: areas/vVERSION.pgm, then its row in areas.csv.
    core::Status appendArea(const AreaVersion& area);
    /// One events.log line (without the newline).
    core::Status appendEvent(const std::string& line);
    /// Hands every appended byte to the kernel (a killed process loses nothing appended before this).
    core::Status flush();

  private:
    struct CloseFile {
        void operator()(std::FILE* f) const { std::fclose(f); }
    };
    using File = std::unique_ptr<std::FILE, CloseFile>;

    explicit RunJournal(std::string dir) : dir_(std::move(dir)) {}
    core::Status append(File& file, const char* name, const std::string& bytes);

    std::string dir_;
    File metrics_;
    File positions_;
    File areas_;
    File events_;
};

/// Makes the run directory `dir` (and its parents) if it is not there; fails naming it.
core::Status makeRunDirectory(const std::string& dir);

/// summary.json and final_positions.csv: what a record holds only once the run is over.
core::Status writeRunEnd(const RunRecord& record, const std::string& dir);

}  // namespace swarm::record
