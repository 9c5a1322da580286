// libFuzzer target: area tiles as they come off the network, CDR bytes decoded by the type support every
// swarm-dvf reader uses (dds::Decoding over the generated one), then assembled as agents and the monitor do.
// The input is a series of tiles, each preceded by its length in one byte.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "swarm/dds/area_tiles.hpp"
#include "swarm/dds/node.hpp"
#include "swarm_msgsPubSubTypes.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    swarm::dds::Decoding<swarm::msg::AreaTilePubSubType> type;
    swarm::dds::AreaAssembler assembler;
    std::size_t at = 0;
    while (at < size) {
        const std::size_t length = std::min<std::size_t>(data[at++], size - at);
        eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(length));
        if (length > 0) {
            std::memcpy(payload.data, data + at, length);
        }
        payload.length = static_cast<std::uint32_t>(length);
        at += length;
        swarm::msg::AreaTile tile;
        if (type.deserialize(&payload, &tile)) {
            (void)assembler.apply(tile);
        }
    }
    (void)assembler.complete();
    (void)assembler.takeChanges();
    return 0;
}
