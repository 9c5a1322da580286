#include "swarm/record/run_record.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>

#include "record_files.hpp"
#include "swarm/core/file.hpp"
#include "swarm/core/limits.hpp"
#include "swarm/core/pgm.hpp"
#include "swarm/record/run_journal.hpp"

namespace swarm::record {
namespace {

/// The string after `"key": "` in summary.json text; empty when absent.
std::string summaryString(const std::string& json, const std::string& key) {
    const std::string needle = "\"" + key + "\": \"";
    const auto at = json.find(needle);
    if (at == std::string::npos) {
        return "";
    }
    const auto begin = at + needle.size();
    return json.substr(begin, json.find('"', begin) - begin);
}

/// A whole number in 0..most under `key` of summary.json (from a file: anything may be there).
core::Result<int> summaryCount(const std::string& json, const std::string& key, int most,
                               const std::string& file) {
    const std::optional<double> v = summaryNumber(json, key);
    if (!v) {
        return core::Error{file + ": \"" + key + "\" is missing"};
    }
    if (!(*v >= 0 && *v <= most) || *v != std::floor(*v)) {
        return core::Error{file + ": \"" + key + "\" = " + std::to_string(*v) +
                           " is not allowed (a whole number in 0.." + std::to_string(most) + ")"};
    }
    return static_cast<int>(*v);
}

/// A positive finite number under `key` of summary.json.
core::Result<double> summaryPositive(const std::string& json, const std::string& key,
                                     const std::string& file) {
    const std::optional<double> v = summaryNumber(json, key);
    if (!v) {
        return core::Error{file + ": \"" + key + "\" is missing"};
    }
    if (!(std::isfinite(*v) && *v > 0)) {
        return core::Error{file + ": \"" + key + "\" = " + std::to_string(*v) +
                           " is not allowed (a positive number)"};
    }
    return *v;
}

/// A measure under `key` of summary.json: a number, or NaN where the summary says null (not finite when
/// written); a key that is not there is an error, not a guess.
core::Result<double> summaryMeasure(const std::string& json, const std::string& key,
                                    const std::string& file) {
    const std::string needle = "\"" + key + "\": ";
    const auto at = json.find(needle);
    if (at == std::string::npos) {
        return core::Error{file + ": \"" + key + "\" is missing"};
    }
    if (json.compare(at + needle.size(), 4, "null") == 0) {
        return std::nan("");
    }
    const std::optional<double> v = summaryNumber(json, key);
    if (!v) {
        return core::Error{file + ": \"" + key + "\" is not a number"};
    }
    return *v;
}

/// The tick the run converged at (null: it did not), a whole number in 0..kMaxTicks when there is one.
core::Result<std::optional<int>> summaryConvergence(const std::string& json, const std::string& file) {
    const auto tick = summaryMeasure(json, "convergence_tick", file);
    if (!tick) {
        return core::Error{tick.error()};
    }
    if (std::isnan(tick.value())) {
        return std::optional<int>{};
    }
    auto count = summaryCount(json, "convergence_tick", core::kMaxTicks, file);
    if (!count) {
        return core::Error{count.error()};
    }
    return std::optional<int>(count.value());
}

/// {"name": count, ...} in the map's (alphabetical) order.
std::string countsObject(const std::map<std::string, std::uint64_t>& counts) {
    std::string out = "{";
    for (const auto& [name, count] : counts) {
        out += (out.size() > 1 ? ", \"" : "\"") + name + "\": " + std::to_string(count);
    }
    return out + "}";
}

std::string quoted(const std::string& s) {
    std::string out = "\"";
    for (const char c : s) {
        switch (c) {
            case '"':
                out += "\\\"";
                break;
            case '\\':
                out += "\\\\";
                break;
            case '\n':
                out += "\\n";
                break;
            case '\t':
                out += "\\t";
                break;
            default:
                if (static_cast<unsigned char>(c) < 0x20) {
                    char buffer[8];
                    std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
                    out += buffer;
                } else {
                    out += c;
                }
        }
    }
    return out + "\"";
}

}  // namespace

namespace files {
namespace {

void appendU32(std::string& out, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) {
        out.push_back(static_cast<char>((v >> (8U * static_cast<unsigned>(k))) & 0xFFU));
    }
}

std::uint32_t readU32(const char* at) {
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) {
        v |= static_cast<std::uint32_t>(static_cast<unsigned char>(at[k])) << (8U * static_cast<unsigned>(k));
    }
    return v;
}

constexpr std::uint32_t kAliveFlag = 1;
constexpr std::uint32_t kConvergedFlag = 2;

std::pair<int, RobotState> readPositionRecord(const char* at) {
    RobotState r;
    r.id = readU32(at + 4);
    r.pos = core::Vec2(std::bit_cast<float>(readU32(at + 8)), std::bit_cast<float>(readU32(at + 12)));
    const std::uint32_t flags = readU32(at + 16);
    r.alive = (flags & kAliveFlag) != 0;
    r.converged = (flags & kConvergedFlag) != 0;
    return {static_cast<int>(readU32(at)), r};
}

/// The significant digits of v's shortest round-trip form: the digits of its scientific form's mantissa,
/// which starts with a non-zero digit (0 aside) and ends without a zero.
int shortestDigits(double v) {
    char buffer[32];
    const std::to_chars_result written =
        std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::scientific);
    const std::string_view text(buffer, written.ptr);
    const std::string_view mantissa = text.substr(0, text.find('e'));
    return static_cast<int>(
        std::count_if(mantissa.begin(), mantissa.end(), [](char c) { return c >= '0' && c <= '9'; }));
}

}  // namespace

void appendPositionRecord(std::string& out, int tick, const RobotState& r) {
    appendU32(out, static_cast<std::uint32_t>(tick));
    appendU32(out, r.id);
    appendU32(out, std::bit_cast<std::uint32_t>(static_cast<float>(r.pos.x())));
    appendU32(out, std::bit_cast<std::uint32_t>(static_cast<float>(r.pos.y())));
    appendU32(out, (r.alive ? kAliveFlag : 0U) | (r.converged ? kConvergedFlag : 0U));
}

std::string number(double v) {
    if (!std::isfinite(v)) {
        return "null";
    }
    // The shortest %g form, from 6 digits up, that reads back as v; to_chars/from_chars format and parse
    // exactly as printf/scanf do, without the locale, ten times faster (a record holds millions of numbers).
    // No %g form with fewer significant digits than v's shortest round-trip form (scientific: the fixed one
    // writes every digit of a large whole number) reads back as v, so the search starts there: one or two
    // tries instead of up to twelve (most positions need 15 to 17 digits).
    char buffer[32];
    std::to_chars_result written{};
    for (int precision = std::max(6, shortestDigits(v)); precision <= 17; ++precision) {
        written = std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::general, precision);
        double back = 0;
        std::from_chars(buffer, written.ptr, back);
        if (back == v) {
            break;
        }
    }
    return {buffer, written.ptr};
}

core::Result<std::vector<TickSample>> parseMetrics(const std::string& text, const std::string& file) {
    std::vector<TickSample> series;
    std::istringstream lines(text);
    std::string line;
    std::getline(lines, line);  // header
    for (int number = 2; std::getline(lines, line); ++number) {
        TickSample t;
        core::PlacementMetrics& m = t.placement;
        char comma = 0;
        std::istringstream row(line);
        row >> t.tick >> comma >> m.coverageRate >> comma >> m.entropy >> comma >> m.entropyNormalized >>
            comma >> m.nearestNeighbourMean >> comma >> m.nearestNeighbourCv >> comma >> t.totalDistance >>
            comma >> t.converged >> comma >> t.alive >> comma >> m.areaCells >> comma >> t.areaVersion;
        if (!row) {
            return core::Error{file + ":" + std::to_string(number) + ": not a metrics row: " + line};
        }
        series.push_back(t);
    }
    return series;
}

core::Result<std::vector<Frame>> parsePositions(const std::string& bytes, const std::string& file) {
    if (bytes.size() % kPositionRecordBytes != 0) {
        return core::Error{file + ": " + std::to_string(bytes.size()) +
                           " bytes is not a whole number of 20-byte records"};
    }
    std::vector<Frame> frames;
    for (std::size_t at = 0; at < bytes.size(); at += kPositionRecordBytes) {
        const auto [tick, state] = readPositionRecord(bytes.data() + at);
        if (frames.empty() || frames.back().tick != tick) {
            frames.push_back({tick, {}});
        }
        frames.back().robots.push_back(state);
    }
    return frames;
}

core::Result<std::vector<AreaVersion>> parseAreas(const std::string& index, const RunFileReader& read,
                                                  const std::string& dir) {
    const auto where = [&](const std::string& name) { return (std::filesystem::path(dir) / name).string(); };
    std::vector<AreaVersion> areas;
    std::istringstream areaLines(index);
    std::string line;
    std::getline(areaLines, line);
    for (int number = 2; std::getline(areaLines, line); ++number) {
        AreaVersion a;
        char comma = 0;
        std::string file;
        std::istringstream row(line);
        row >> a.tick >> comma >> a.version >> comma >> file;
        if (!row && !row.eof()) {
            return core::Error{where("areas.csv") + ":" + std::to_string(number) +
                               ": not an area row: " + line};
        }
        const auto pgm = read(file);
        if (!pgm) {
            return core::Error{where(file) + ": cannot open the area listed in areas.csv"};
        }
        auto grid = core::parsePgm(*pgm, where(file));
        if (!grid) {
            return core::Error{grid.error()};
        }
        a.grid = std::move(grid).value();
        areas.push_back(std::move(a));
    }
    return areas;
}

}  // namespace files

namespace {

/// {"node": [ids], ...}.
std::string robotsByNodeJson(const std::map<std::string, std::vector<std::uint32_t>>& byNode) {
    std::string out = "{";
    for (const auto& [node, ids] : byNode) {
        out += (out.size() > 1 ? ", " : "") + quoted(node) + ": [";
        for (std::size_t k = 0; k < ids.size(); ++k) {
            out += (k > 0 ? ", " : "") + std::to_string(ids[k]);
        }
        out += "]";
    }
    return out + "}";
}

/// [{"from": ..., "to": ..., ...}, ...], one line each.
std::string betweenNodesJson(const std::vector<NodePairDelivery>& pairs) {
    std::string out = "[";
    for (const NodePairDelivery& p : pairs) {
        out += std::string(out.size() > 1 ? "," : "") + "\n      {\"from\": " + quoted(p.from) +
               ", \"to\": " + quoted(p.to) + ", \"expected\": " + std::to_string(p.expected) +
               ", \"heard\": " + std::to_string(p.heard) + ", \"delivery\": " +
               (p.expected > 0 ? files::number(static_cast<double>(p.heard) / static_cast<double>(p.expected))
                               : std::string("null")) +
               ", \"beacon_age_mean_ms\": " + files::number(p.beaconAgeMeanMs) +
               ", \"loss_rate\": " + files::number(p.lossRate) + "}";
    }
    return out + (pairs.empty() ? "]" : "\n    ]");
}

/// summary.json's "network".
std::string networkJson(const NetworkSummary& n) {
    std::ostringstream out;
    out << "{\n"
        << "    \"transport\": \"" << n.transport << "\",\n"
        << "    \"discovery\": \"" << n.discovery << "\",\n"
        << "    \"dds_chosen_by\": \"" << n.ddsChosenBy << "\",\n"
        << "    \"mailboxes\": " << (n.mailboxes ? "true" : "false") << ",\n"
        << "    \"security\": \"" << n.security << "\",\n"
        << "    \"agent_processes\": " << n.agentProcesses << ",\n"
        << "    \"beacons_received_by_agents\": " << n.beaconsReceivedByAgents << ",\n"
        << "    \"beacons_lost_by_agents\": " << n.beaconsLostByAgents << ",\n"
        << "    \"agent_loss_rate\": " << files::number(n.agentLossRate) << ",\n"
        << "    \"agent_beacon_age_mean_ms\": " << files::number(n.agentBeaconAgeMeanMs) << ",\n"
        << "    \"beacons_at_monitor\": " << n.beaconsAtMonitor << ",\n"
        << "    \"beacon_age_p50_ms\": " << files::number(n.beaconAgeP50Ms) << ",\n"
        << "    \"beacon_age_p99_ms\": " << files::number(n.beaconAgeP99Ms) << ",\n"
        << "    \"all_joined_seconds\": "
        << (n.allJoinedSeconds ? files::number(*n.allJoinedSeconds) : "null") << ",\n"
        << "    \"in_range_delivery\": " << (n.inRangeDelivery ? files::number(*n.inRangeDelivery) : "null")
        << ",\n"
        << "    \"loop_overruns\": " << n.loopOverruns << ",\n"
        << "    \"longest_silence\": "
        << (n.longestSilence ? "{\"agent\": " + std::to_string(n.longestSilence->agent) +
                                   ", \"ms\": " + files::number(n.longestSilence->ms) + ", \"ended_at_s\": " +
                                   files::number(n.longestSilence->endedAtSeconds) + "}"
                             : std::string("null"))
        << ",\n"
        << "    \"steady_state\": "
        << (n.steadyState ? "{\"from_tick\": " + std::to_string(n.steadyState->fromTick) +
                                ", \"beacons_received_by_agents_per_tick\": " +
                                files::number(n.steadyState->beaconsReceivedByAgentsPerTick) + "}"
                          : std::string("null"))
        << ",\n"
        << "    \"rejected\": {\"at_monitor\": " << countsObject(n.rejectedAtMonitor)
        << ", \"by_agents\": " << countsObject(n.rejectedByAgents)
        << ", \"at_world\": " << countsObject(n.rejectedAtWorld) << "},\n"
        << "    \"nodes\": " << robotsByNodeJson(n.robotsByNode) << ",\n"
        << "    \"between_nodes\": " << betweenNodesJson(n.betweenNodes) << "\n  }";
    return out.str();
}

std::string linkJson(const core::LinkParams& link) {
    std::ostringstream out;
    out << "{\"loss\": " << files::number(link.lossProbability)
        << ", \"burst_start\": " << files::number(link.burstStart)
        << ", \"burst_end\": " << files::number(link.burstEnd)
        << ", \"latency_ms\": " << files::number(link.latencyMs)
        << ", \"jitter_ms\": " << files::number(link.jitterMs)
        << ", \"range_cells\": " << files::number(link.rangeCells) << "}";
    return out.str();
}

std::string partitionsJson(const std::vector<PartitionEffect>& partitions) {
    std::ostringstream out;
    out << "[";
    for (std::size_t k = 0; k < partitions.size(); ++k) {
        const PartitionEffect& e = partitions[k];
        out << (k ? ",\n    " : "\n    ") << "{\"start_tick\": " << e.partition.startTick
            << ", \"end_tick\": " << e.partition.endTick << ", \"agents\": [";
        for (std::size_t i = 0; i < e.partition.group.size(); ++i) {
            out << (i ? ", " : "") << e.partition.group[i];
        }
        out << "], \"coverage_at_start\": " << files::number(e.coverageAtStart)
            << ", \"coverage_at_heal\": " << files::number(e.coverageAtHeal)
            << ", \"coverage_final\": " << files::number(e.coverageFinal)
            << ", \"recovered_tick\": " << (e.recoveredTick ? std::to_string(*e.recoveredTick) : "null")
            << "}";
    }
    out << "\n  ]";
    return out.str();
}

std::string kernelJson(const KernelImpairment& k) {
    std::ostringstream out;
    out << "{\"loss\": " << files::number(k.lossProbability) << ", \"delay_ms\": " << files::number(k.delayMs)
        << ", \"jitter_ms\": " << files::number(k.jitterMs)
        << ", \"tc_netem_in_kernel\": " << (k.netemInKernel ? "true" : "false") << "}";
    return out.str();
}

std::string continuityJson(const RecordContinuity& c) {
    std::ostringstream out;
    out << "{\"monitor_restarts\": " << c.monitorRestarts << ", \"world_restarts\": " << c.worldRestarts
        << ", \"ticks_missing\": " << c.ticksMissing << ", \"unheard_since_restart\": [";
    for (std::size_t k = 0; k < c.unheardSinceRestart.size(); ++k) {
        out << (k > 0 ? ", " : "") << c.unheardSinceRestart[k];
    }
    out << "]}";
    return out.str();
}

/// The placement's figures at the end, and how the robots stand on the area's levels.
std::string finalPlacementFields(const core::PlacementMetrics& m) {
    std::ostringstream out;
    out << "  \"coverage_rate\": " << files::number(m.coverageRate) << ",\n"
        << "  \"covered_cells\": " << m.coveredCells << ",\n"
        << "  \"area_cells\": " << m.areaCells << ",\n"
        << "  \"entropy\": " << files::number(m.entropy) << ",\n"
        << "  \"entropy_normalized\": " << files::number(m.entropyNormalized) << ",\n"
        << "  \"nn_distance_mean\": " << files::number(m.nearestNeighbourMean) << ",\n"
        << "  \"nn_distance_cv\": " << files::number(m.nearestNeighbourCv) << ",\n";
    return out.str();
}

}  // namespace

std::string summaryJson(const RunSummary& s) {
    const core::PlacementMetrics& m = s.final;
    std::ostringstream out;
    out << "{\n"
        << "  \"scenario\": " << quoted(s.scenario) << ",\n"
        << "  \"mode\": " << quoted(s.mode) << ",\n"
        << "  \"controller\": " << quoted(s.controller) << ",\n"
        << "  \"controller_parameters\": "
        << (s.controllerParameters.empty() ? "null" : s.controllerParameters) << ",\n"
        << "  \"seed\": " << s.seed << ",\n"
        << "  \"agents\": " << s.agents << ",\n"
        << "  \"alive\": " << s.alive << ",\n"
        << "  \"r_cov\": " << files::number(s.rCovCells) << ",\n"
        << "  \"tick_ms\": " << files::number(s.tickMs) << ",\n"
        << "  \"ticks\": " << s.ticks << ",\n"
        << "  \"sample_every_ticks\": " << s.sampleEveryTicks << ",\n"
        << "  \"convergence_tick\": " << (s.convergenceTick ? std::to_string(*s.convergenceTick) : "null")
        << ",\n"
        << finalPlacementFields(m) << "  \"total_distance\": " << files::number(s.totalDistance) << ",\n"
        << "  \"robots_per_level\": [";
    for (std::size_t k = 0; k < m.robotsPerLevel.size(); ++k) {
        out << (k ? ", " : "") << m.robotsPerLevel[k];
    }
    out << "],\n"
        << "  \"link_configured\": " << linkJson(s.link);
    if (s.network) {
        out << ",\n  \"network\": " << networkJson(*s.network);
    }
    if (!s.partitions.empty()) {
        out << ",\n  \"partitions\": " << partitionsJson(s.partitions);
    }
    if (s.kernel) {
        out << ",\n  \"kernel_configured\": " << kernelJson(*s.kernel);
    }
    if (s.continuity) {
        out << ",\n  \"record\": " << continuityJson(*s.continuity);
    }
    out << "\n}\n";
    return out.str();
}

int ticksMissing(const std::vector<TickSample>& series) {
    int missing = 0;
    for (std::size_t k = 1; k < series.size(); ++k) {
        missing += std::max(0, series[k].tick - series[k - 1].tick - 1);
    }
    return missing;
}

std::vector<PartitionEffect> partitionEffects(const std::vector<TickSample>& series,
                                              const std::vector<core::Partition>& partitions) {
    std::vector<PartitionEffect> effects;
    if (series.empty()) {
        return effects;
    }
    const auto firstAtOrAfter = [&](int tick) {
        return std::find_if(series.begin(), series.end(),
                            [&](const TickSample& t) { return t.tick >= tick; });
    };
    const double final = series.back().placement.coverageRate;
    for (const core::Partition& p : partitions) {
        const auto start = firstAtOrAfter(p.startTick);
        if (start == series.end()) {
            continue;  // the run ended before the partition began
        }
        PartitionEffect e{p, start->placement.coverageRate, 0.0, final, std::nullopt};
        const auto heal = firstAtOrAfter(p.endTick);
        e.coverageAtHeal = (heal == series.end() ? series.back() : *heal).placement.coverageRate;
        const auto recovered = std::find_if(heal, series.end(), [&](const TickSample& t) {
            return t.placement.coverageRate >= final - 0.01;
        });
        if (recovered != series.end()) {
            e.recoveredTick = recovered->tick;
        }
        effects.push_back(std::move(e));
    }
    return effects;
}

std::optional<double> summaryNumber(const std::string& summaryJson, const std::string& key) {
    const std::string needle = "\"" + key + "\": ";
    const auto at = summaryJson.find(needle);
    if (at == std::string::npos) {
        return std::nullopt;
    }
    const char* begin = summaryJson.c_str() + at + needle.size();
    char* end = nullptr;
    const double value = std::strtod(begin, &end);
    if (end == begin) {
        return std::nullopt;  // null, or not a number
    }
    return value;
}

std::string metricsCsvHeader() {
    return "tick,coverage_rate,entropy,entropy_normalized,nn_distance_mean,nn_distance_cv,total_distance,"
           "converged,alive,area_cells,area_version";
}

std::string metricsCsvRow(const TickSample& t) {
    const core::PlacementMetrics& m = t.placement;
    std::ostringstream out;
    out << t.tick << ',' << files::number(m.coverageRate) << ',' << files::number(m.entropy) << ','
        << files::number(m.entropyNormalized) << ',' << files::number(m.nearestNeighbourMean) << ','
        << files::number(m.nearestNeighbourCv) << ',' << files::number(t.totalDistance) << ',' << t.converged
        << ',' << t.alive << ',' << m.areaCells << ',' << t.areaVersion;
    return out.str();
}

core::Status writeRunEnd(const RunRecord& record, const std::string& dir) {
    const auto write = [&](const std::string& name, const std::string& content) -> core::Status {
        const std::string path = (std::filesystem::path(dir) / name).string();
        std::ofstream out(path);
        out << content;
        if (!out) {
            return core::Error{path + ": write failed"};
        }
        return {};
    };
    if (auto r = write("summary.json", summaryJson(record.summary)); !r) {
        return r;
    }
    std::ostringstream positions;
    positions << "id,x,y\n";
    for (const RobotPosition& p : record.finalPositions) {
        positions << p.id << ',' << files::number(p.pos.x()) << ',' << files::number(p.pos.y()) << '\n';
    }
    return write("final_positions.csv", positions.str());
}

core::Status writeRunDirectory(const RunRecord& record, const std::string& dir) {
    auto journal = RunJournal::create(dir);
    if (!journal) {
        return core::Error{journal.error()};
    }
    RunJournal& j = journal.value();
    for (const Frame& f : record.frames) {
        if (auto r = j.appendFrame(f); !r) {
            return r;
        }
    }
    for (const TickSample& sample : record.series) {
        if (auto r = j.appendSample(sample); !r) {
            return r;
        }
    }
    for (const AreaVersion& a : record.areas) {
        if (auto r = j.appendArea(a); !r) {
            return r;
        }
    }
    for (const std::string& line : record.events) {
        if (auto r = j.appendEvent(line); !r) {
            return r;
        }
    }
    if (auto r = j.flush(); !r) {
        return r;
    }
    return writeRunEnd(record, dir);
}

core::Result<RunRecord> readRunDirectory(const std::string& dir) {
    namespace fs = std::filesystem;
    return parseRunFiles(
        [&](const std::string& name) -> std::optional<std::string> {
            auto text = core::readInputFile((fs::path(dir) / name).string(), name);
            return text ? std::optional<std::string>(std::move(text).value()) : std::nullopt;
        },
        dir);
}

namespace {

/// What a record's summary.json says (`file`: its path, for the messages), into `s`.
core::Status readSummary(const std::string& summary, const std::string& file, RunSummary& s) {
    s.scenario = summaryString(summary, "scenario");
    s.mode = summaryString(summary, "mode");
    s.controller = summaryString(summary, "controller");
    const auto agents = summaryCount(summary, "agents", core::kMaxAgents, file);
    const auto ticks = summaryCount(summary, "ticks", core::kMaxTicks, file);
    const auto rCov = summaryPositive(summary, "r_cov", file);
    const auto tickMs = summaryPositive(summary, "tick_ms", file);
    for (const std::string& fault : {agents.error(), ticks.error(), rCov.error(), tickMs.error()}) {
        if (!fault.empty()) {
            return core::Error{fault};
        }
    }
    s.agents = agents.value();
    s.ticks = ticks.value();
    // Records made before sampling hold every tick.
    if (summaryNumber(summary, "sample_every_ticks")) {
        const auto every = summaryCount(summary, "sample_every_ticks", core::kMaxTicks, file);
        if (!every || every.value() < 1) {
            return core::Error{every ? file + ": \"sample_every_ticks\" must be at least 1" : every.error()};
        }
        s.sampleEveryTicks = every.value();
    }
    s.rCovCells = rCov.value();
    s.tickMs = tickMs.value();
    const auto alive = summaryCount(summary, "alive", core::kMaxAgents, file);
    const auto convergence = summaryConvergence(summary, file);
    const auto coverage = summaryMeasure(summary, "coverage_rate", file);
    const auto entropy = summaryMeasure(summary, "entropy", file);
    const auto entropyNormalized = summaryMeasure(summary, "entropy_normalized", file);
    const auto distance = summaryMeasure(summary, "total_distance", file);
    for (const std::string& fault : {alive.error(), convergence.error(), coverage.error(), entropy.error(),
                                     entropyNormalized.error(), distance.error()}) {
        if (!fault.empty()) {
            return core::Error{fault};
        }
    }
    s.alive = alive.value();
    s.convergenceTick = convergence.value();
    s.final.coverageRate = coverage.value();
    s.final.entropy = entropy.value();
    s.final.entropyNormalized = entropyNormalized.value();
    s.totalDistance = distance.value();
    return {};
}

}  // namespace

core::Result<RunRecord> parseRunFiles(const RunFileReader& read, const std::string& dir) {
    namespace fs = std::filesystem;
    const auto where = [&](const std::string& name) { return (fs::path(dir) / name).string(); };
    RunRecord record;
    const auto summary = read("summary.json");
    if (!summary) {
        return core::Error{where("summary.json") + ": cannot open it (is " + dir + " a run directory?)"};
    }
    if (const core::Status known = readSummary(*summary, where("summary.json"), record.summary); !known) {
        return core::Error{known.error()};
    }

    const auto metrics = read("metrics.csv");
    if (!metrics) {
        return core::Error{where("metrics.csv") + ": cannot open it"};
    }
    auto series = files::parseMetrics(*metrics, where("metrics.csv"));
    if (!series) {
        return core::Error{series.error()};
    }
    record.series = std::move(series).value();

    const auto positions = read("positions.bin");
    if (!positions) {
        return core::Error{where("positions.bin") +
                           ": cannot open it (runs recorded before positions were kept "
                           "cannot be replayed)"};
    }
    auto frames = files::parsePositions(*positions, where("positions.bin"));
    if (!frames) {
        return core::Error{frames.error()};
    }
    record.frames = std::move(frames).value();

    const auto index = read("areas.csv");
    if (!index) {
        return core::Error{where("areas.csv") + ": cannot open it"};
    }
    auto areas = files::parseAreas(*index, read, dir);
    if (!areas) {
        return core::Error{areas.error()};
    }
    record.areas = std::move(areas).value();
    if (record.areas.empty()) {
        return core::Error{where("areas.csv") + ": lists no area"};
    }
    return record;
}

}  // namespace swarm::record
