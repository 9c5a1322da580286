// libFuzzer target: scenario text as a user's file would hold it (bench/fuzz.sh). The map is left to the
// caller (as an agent does) so that only the parser, the defaults and the validation run.
#include <cstddef>
#include <cstdint>
#include <string>

#include "swarm/config/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    (void)swarm::config::parseScenario(text, "fuzz.textproto", {}, swarm::config::MapSource::External);
    return 0;
}
