#pragma once
// The run directory's file formats (docs/records.md), shared by the whole-record writer and reader
// (run_record.cpp) and the journal that writes and continues a record as the run goes (run_journal.cpp).

#include <string>
#include <vector>

#include "swarm/core/result.hpp"
#include "swarm/record/run_record.hpp"

namespace swarm::record::files {

/// One positions.bin record (kPositionRecordBytes) appended to `out`.
void appendPositionRecord(std::string& out, int tick, const RobotState& robot);

/// metrics.csv text (header line first) as samples; fails naming `file` and the line that is not a row.
core::Result<std::vector<TickSample>> parseMetrics(const std::string& text, const std::string& file);
/// positions.bin bytes as frames; fails when the size is not a whole number of records.
core::Result<std::vector<Frame>> parsePositions(const std::string& bytes, const std::string& file);
/// areas.csv text and the PGM files it lists (read through `read`); `dir` names them in messages.
core::Result<std::vector<AreaVersion>> parseAreas(const std::string& index, const RunFileReader& read,
                                                  const std::string& dir);

/// Shortest text that reads back as the same double; JSON has no NaN or infinity, so those are null.
std::string number(double v);

}  // namespace swarm::record::files
