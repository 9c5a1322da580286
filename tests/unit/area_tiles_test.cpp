#include "swarm/dds/area_tiles.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "swarm/core/pgm.hpp"
#include "swarm/dds/node.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm_msgsPubSubTypes.h"
#include "test_support.hpp"

using swarm::core::AreaGrid;
using swarm::core::Cell;
namespace msg = swarm::msg;

TEST(AreaTiles, AllTilesInAnyOrderRebuildTheMapExactly) {
    const auto map = swarm::core::loadPgm(swarm::test::sourcePath("maps/star_density.pgm"));
    ASSERT_TRUE(map) << map.error();
    auto tiles = swarm::dds::cutTiles(map.value(), 0);
    EXPECT_EQ(tiles.size(), 16u);  // 100 x 100 in 32-cell tiles: 4 x 4, the last row and column smaller
    std::reverse(tiles.begin(), tiles.end());
    swarm::dds::AreaAssembler assembler;
    for (std::size_t i = 0; i < tiles.size(); ++i) {
        EXPECT_FALSE(assembler.complete());
        EXPECT_EQ(assembler.apply(tiles[i]), swarm::dds::TileOutcome::Applied);
    }
    ASSERT_TRUE(assembler.complete());
    EXPECT_EQ(assembler.grid(), map.value());
}

TEST(AreaTiles, AChangeRepublishesOnlyTheTilesItTouchesAndOldVersionsAreIgnored) {
    swarm::core::AreaGrid grid(100, 100, 1);
    swarm::dds::AreaAssembler assembler;
    for (const auto& t : swarm::dds::cutTiles(grid, 0)) {
        assembler.apply(t);
    }
    EXPECT_TRUE(assembler.takeChanges().empty()) << "receiving the map changes nothing";
    const std::vector<swarm::core::Cell> changed = {{5, 5}, {6, 6}, {70, 90}};
    for (const swarm::core::Cell& c : changed) {
        grid.setLevel(c, 0);
    }
    const auto update = swarm::dds::cutTiles(grid, 1, &changed);
    ASSERT_EQ(update.size(), 2u);
    EXPECT_EQ(update[0].tiles_in_version(), 2u);
    for (const auto& t : update) {
        EXPECT_EQ(assembler.apply(t), swarm::dds::TileOutcome::Applied);
    }
    EXPECT_EQ(assembler.grid(), grid);
    EXPECT_EQ(assembler.version(), 1u);
    EXPECT_EQ(assembler.takeChanges(), changed) << "the cells whose level changed, not the tiles'";
    // A late copy of version 0 must not undo the change.
    EXPECT_EQ(assembler.apply(swarm::dds::cutTiles(swarm::core::AreaGrid(100, 100, 1), 0)[0]),
              swarm::dds::TileOutcome::Stale);
    EXPECT_EQ(assembler.grid(), grid);
}

TEST(AreaTiles, TilesThatDoNotFitTheMapAreRefusedAndChangeNothing) {
    const swarm::core::AreaGrid map(100, 100, 1);
    swarm::dds::AreaAssembler assembler;
    for (const auto& t : swarm::dds::cutTiles(map, 0)) {
        ASSERT_EQ(assembler.apply(t), swarm::dds::TileOutcome::Applied);
    }
    const msg::AreaTile good = swarm::dds::cutTiles(map, 1)[5];
    const auto refused = [&](auto&& spoil) {
        msg::AreaTile t = good;
        spoil(t);
        return assembler.apply(t) == swarm::dds::TileOutcome::Malformed;
    };
    EXPECT_TRUE(refused([](msg::AreaTile& t) { t.map_width(4'000'000'000u); })) << "no 4e9-cell grid";
    EXPECT_TRUE(refused([](msg::AreaTile& t) { t.map_width(200); })) << "the run's map keeps its size";
    EXPECT_TRUE(refused([](msg::AreaTile& t) { t.origin_col(90); })) << "past the map's edge";
    EXPECT_TRUE(refused([](msg::AreaTile& t) { t.origin_row(4'294'967'295u); })) << "no wrap-around";
    EXPECT_TRUE(refused([](msg::AreaTile& t) { t.levels().pop_back(); })) << "half a run";
    EXPECT_TRUE(refused([](msg::AreaTile& t) {
        t.levels().insert(t.levels().end(), {1, 0});
    })) << "one cell too many";
    EXPECT_TRUE(refused([](msg::AreaTile& t) { t.levels()[0] = 0; })) << "a run of no cells";
    EXPECT_TRUE(refused([](msg::AreaTile& t) { t.tile_id(1000); }));
    EXPECT_TRUE(refused([](msg::AreaTile& t) { t.tile_size(0); }));
    EXPECT_TRUE(refused([](msg::AreaTile& t) { t.tile_size(64); }))
        << "the world cuts kTileCells-sided tiles";
    EXPECT_EQ(assembler.grid(), map);
    EXPECT_EQ(assembler.version(), 0u);
    EXPECT_EQ(assembler.apply(good), swarm::dds::TileOutcome::Applied);
}

TEST(AreaTiles, LevelsTravelRunLengthCodedAndCodeBackExactly) {
    std::vector<std::uint8_t> levels(1024, 0);  // a 32 x 32 tile outside the area but for a strip
    std::fill(levels.begin() + 300, levels.begin() + 340, std::uint8_t{3});
    levels[1023] = 1;
    const std::vector<std::uint8_t> runs = swarm::dds::runLengthEncode(levels);
    EXPECT_EQ(runs, (std::vector<std::uint8_t>{255, 0, 45, 0, 40, 3, 255, 0, 255, 0, 173, 0, 1, 1}));
    EXPECT_EQ(swarm::dds::runLengthDecode(runs, 1024), levels);
    EXPECT_FALSE(swarm::dds::runLengthDecode(runs, 1023)) << "codes one cell more than asked";
    EXPECT_EQ(swarm::dds::runLengthDecode({}, 0), std::vector<std::uint8_t>{});
}

TEST(BeaconTopics, AnAgentReadsItsCellAndTheEightAround) {
    const auto names = swarm::dds::neighbourhoodBeaconTopics(2, 3);
    ASSERT_EQ(names.size(), 9u);
    EXPECT_NE(std::find(names.begin(), names.end(), swarm::dds::beaconTopic(2, 3)), names.end());
    EXPECT_NE(std::find(names.begin(), names.end(), swarm::dds::beaconTopic(1, 4)), names.end());
    EXPECT_EQ(std::find(names.begin(), names.end(), swarm::dds::beaconTopic(4, 3)), names.end());
}

TEST(BeaconTopics, CellsAreSquaresOfThePerceptionRangeAndNegativeOnesExist) {
    EXPECT_EQ(swarm::dds::beaconCell(39.9, 0.0, 20.0), std::make_pair(1, 0));
    EXPECT_EQ(swarm::dds::beaconCell(-0.1, 45.0, 20.0), std::make_pair(-1, 2));
}

TEST(BeaconTopics, EveryTopicNameIsOneOtherDdsImplementationsAccept) {
    using swarm::dds::isPortableTopicName;
    for (const char* fixed :
         {swarm::dds::kAreaTileTopic, swarm::dds::kRunControlTopic, swarm::dds::kTelemetryTopic,
          swarm::dds::kJoinRequestTopic, swarm::dds::kAssignmentTopic, swarm::dds::kPheromoneDepositTopic,
          swarm::dds::kPheromoneTileTopic, swarm::dds::kAllBeaconsTopic}) {
        EXPECT_TRUE(isPortableTopicName(fixed)) << fixed;
    }
    for (int x = -1; x <= 12; ++x) {
        for (const std::string& name : swarm::dds::neighbourhoodBeaconTopics(x, -x)) {
            EXPECT_TRUE(isPortableTopicName(name)) << name;
        }
    }
    EXPECT_EQ(swarm::dds::beaconTopic(-1, 3), "swarm/beacon/cell_m1_3");
    EXPECT_NE(swarm::dds::beaconTopic(-1, 3), swarm::dds::beaconTopic(1, 3));
    EXPECT_FALSE(isPortableTopicName("swarm/beacon/cell.1.2"));
    EXPECT_FALSE(isPortableTopicName("swarm-beacon"));
    EXPECT_FALSE(isPortableTopicName("1swarm"));
    EXPECT_FALSE(isPortableTopicName(""));
}

TEST(NetworkOptions, BadDomainsServersAndCombinationsAreRefusedBeforeAnythingStarts) {
    swarm::dds::NetworkOptions o;
    o.domain = 233;
    EXPECT_NE(swarm::dds::validate(o).error().find("0..232"), std::string::npos);
    o.domain = 5;
    o.transport = swarm::dds::Transport::Udp;
    for (const char* bad : {"localhost", "discovery-0:", "discovery-0:0", "discovery-0:65536", ":11811",
                            "disc overy:11811", "10.0.0.1:11811x"}) {
        o.discoveryServers = {bad};
        EXPECT_NE(swarm::dds::validate(o).error().find("HOST:PORT"), std::string::npos) << bad;
    }
    o.discoveryServers = {"127.0.0.1:11811", "discovery-1:11811", "ds.swarm_net.local:7400"};
    EXPECT_TRUE(swarm::dds::validate(o));
    o.discoveryServers.assign(swarm::dds::kMaxDiscoveryServers + 1, "127.0.0.1:11811");
    EXPECT_NE(swarm::dds::validate(o).error().find("at most"), std::string::npos);
    o.discoveryServers = {"127.0.0.1:11811"};
    o.transport = swarm::dds::Transport::Shm;
    EXPECT_NE(swarm::dds::validate(o).error().find("udp"), std::string::npos);
    o.discoveryServers.clear();
    o.mailboxes = swarm::dds::Mailboxes::PostAndOwn;
    EXPECT_NE(swarm::dds::validate(o).error().find("mailboxes carry UDP's user data"), std::string::npos);
    o.transport = swarm::dds::Transport::Udp;
    EXPECT_TRUE(swarm::dds::validate(o)) << "one IPv4 interface, 127.0.0.1";
    for (const std::vector<std::string>& interfaces :
         {std::vector<std::string>{"127.0.0.1", "10.0.0.2"}, std::vector<std::string>{"agent-3"}}) {
        o.interfaces = interfaces;  // two would post every datagram twice; a name is not an address
        EXPECT_NE(swarm::dds::validate(o).error().find("one IPv4 interface"), std::string::npos);
    }
}

// Found by bench/fuzz.sh (area_tiles): the generated type support threw out of deserialize() on payloads
// any participant can send, which in a reader's take() ends the process.
TEST(Decoding, APayloadTheCdrDecoderThrowsOnIsASampleThatDoesNotDecode) {
    const auto payloadOf = [](std::vector<unsigned char> bytes) {
        eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
        std::copy(bytes.begin(), bytes.end(), payload.data);
        payload.length = static_cast<std::uint32_t>(bytes.size());
        return payload;
    };
    swarm::dds::Decoding<msg::AreaTilePubSubType> tiles;
    msg::AreaTile tile;
    auto badEncapsulation = payloadOf({0x34, 0x00, 0x01, 0x00, 0, 0, 0, 0});
    EXPECT_FALSE(tiles.deserialize(&badEncapsulation, &tile));

    swarm::dds::Decoding<msg::BeaconPubSubType> beacons;
    msg::Beacon beacon;
    beacon.converged(true);
    eprosima::fastrtps::rtps::SerializedPayload_t good(beacons.m_typeSize);
    ASSERT_TRUE(beacons.serialize(&beacon, &good));
    // `converged`, then 3 bytes of alignment and the 4 of `node`: set neither 0 nor 1.
    const std::uint32_t convergedAt = good.length - 8;
    ASSERT_EQ(good.data[convergedAt], 1);
    good.data[convergedAt] = 7;
    msg::Beacon back;
    EXPECT_FALSE(beacons.deserialize(&good, &back));
    msg::Beacon fine;
    auto again = payloadOf(std::vector<unsigned char>(good.data, good.data + good.length));
    again.data[convergedAt] = 1;
    EXPECT_TRUE(beacons.deserialize(&again, &fine));
    EXPECT_TRUE(fine.converged());
}
