// libFuzzer target: the files of a run directory as `swarm replay` reads them. The input holds the files
// one after the other, each but the last after its length (2 bytes, little-endian), in this order:
// summary.json, metrics.csv, positions.bin, areas.csv; the rest is what every PGM named by areas.csv holds.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "swarm/record/run_record.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::array<std::string, 5> parts;
    std::size_t at = 0;
    for (std::size_t k = 0; k + 1 < parts.size() && at + 2 <= size; ++k) {
        const std::size_t length = std::min<std::size_t>(data[at] | (data[at + 1] << 8), size - at - 2);
        parts[k].assign(reinterpret_cast<const char*>(data + at + 2), length);
        at += 2 + length;
    }
    if (at < size) {
        parts.back().assign(reinterpret_cast<const char*>(data + at), size - at);
    }
    const auto read = [&](const std::string& name) -> std::optional<std::string> {
        if (name == "summary.json")
            return parts[0];
        if (name == "metrics.csv")
            return parts[1];
        if (name == "positions.bin")
            return parts[2];
        if (name == "areas.csv")
            return parts[3];
        return parts[4];
    };
    (void)swarm::record::parseRunFiles(read, "fuzz-run");
    return 0;
}
