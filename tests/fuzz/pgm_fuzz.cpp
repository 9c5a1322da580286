// libFuzzer target: the bytes of a map file (P2 or P5 PGM), as `--map` or a scenario's `map:` reads them.
#include <cstddef>
#include <cstdint>
#include <string>

#include "swarm/core/pgm.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    (void)swarm::core::parsePgm(std::string(reinterpret_cast<const char*>(data), size), "fuzz.pgm");
    return 0;
}
