// A participant's endpoints: each one made, or the reason it could not be, carried by value (no
// last-error slot to read afterwards), and several made in a row checked once through EndpointBatch.
#include "swarm/dds/node.hpp"

#include <gtest/gtest.h>

#include "swarm/dds/topics.hpp"
#include "swarm_msgsPubSubTypes.h"
#include "test_processes.hpp"

namespace {

using namespace swarm_test;
namespace msg = swarm::msg;

constexpr int kDomain = 129;

swarm::dds::NetworkOptions udpOptions() {
    swarm::dds::NetworkOptions network;
    network.domain = kDomain;
    network.qosFile = kSource + "/common/dds/swarm_qos.xml";
    network.transport = swarm::dds::Transport::Udp;
    return network;
}

std::unique_ptr<swarm::dds::Node> makeNode() {
    return swarm::dds::Node::create(udpOptions(), "node-test").value();
}

TEST(Node, FindsDiscoveryServersByNameAndSaysWhichNameDoesNotResolve) {
    swarm::dds::NetworkOptions byName = udpOptions();
    byName.discoveryServers = {"127.0.0.1:11811", "localhost:11812"};
    auto client = swarm::dds::Node::create(byName, "node-test-client");
    EXPECT_TRUE(client) << client.error();

    swarm::dds::NetworkOptions unknown = udpOptions();
    unknown.discoveryServers = {"localhost:11811", "no-such-server.invalid:11811"};
    auto refused = swarm::dds::Node::create(unknown, "node-test-unknown");
    ASSERT_FALSE(refused);
    EXPECT_NE(refused.error().find("discovery server \"no-such-server.invalid:11811\": cannot resolve"),
              std::string::npos)
        << refused.error();
}

TEST(Node, MakesTheEndpointsItIsAskedForAndSaysWhyItCannotMakeOthers) {
    const auto node = makeNode();
    auto* publisher = node->publisher();
    auto* subscriber = node->subscriber();

    auto beacons = node->writerOn<msg::BeaconPubSubType>(publisher, swarm::dds::beaconTopic(2, 3),
                                                         swarm::dds::kBeaconWriterProfile);
    ASSERT_TRUE(beacons) << beacons.error();
    EXPECT_NE(beacons.value(), nullptr);
    auto control = node->readerOn<msg::RunControlPubSubType>(subscriber, swarm::dds::kRunControlTopic,
                                                             swarm::dds::kStateReaderProfile);
    ASSERT_TRUE(control) << control.error();
    EXPECT_NE(control.value(), nullptr);

    // A name Cyclone DDS and others refuse: no topic, so no endpoint, and the name in the message.
    auto badName =
        node->writerOn<msg::BeaconPubSubType>(publisher, "beacon cell 2/3", swarm::dds::kBeaconWriterProfile);
    ASSERT_FALSE(badName);
    EXPECT_NE(badName.error().find("\"beacon cell 2/3\""), std::string::npos) << badName.error();

    // A profile the QoS file does not have: the topic and the profile in the message.
    auto noProfile = node->readerOn<msg::TelemetryPubSubType>(subscriber, swarm::dds::kTelemetryTopic,
                                                              "swarm.no.such.profile");
    ASSERT_FALSE(noProfile);
    EXPECT_NE(noProfile.error().find(swarm::dds::kTelemetryTopic), std::string::npos) << noProfile.error();
    EXPECT_NE(noProfile.error().find("swarm.no.such.profile"), std::string::npos) << noProfile.error();
}

TEST(Node, AnEndpointBatchPassesWhatWasMadeAndKeepsTheFirstFailure) {
    const auto node = makeNode();
    auto* publisher = node->publisher();
    swarm::dds::EndpointBatch made;
    EXPECT_NE(made(node->writerOn<msg::TelemetryPubSubType>(publisher, swarm::dds::kTelemetryTopic,
                                                            swarm::dds::kEventWriterProfile)),
              nullptr);
    EXPECT_TRUE(made.status());
    EXPECT_EQ(made(node->writerOn<msg::TelemetryPubSubType>(publisher, swarm::dds::kTelemetryTopic,
                                                            "swarm.first.missing")),
              nullptr);
    EXPECT_EQ(made(node->writerOn<msg::TelemetryPubSubType>(publisher, swarm::dds::kTelemetryTopic,
                                                            "swarm.second.missing")),
              nullptr);
    // Made after a failure, still passed through: the caller checks once, at the end.
    EXPECT_NE(made(node->writerOn<msg::AreaTilePubSubType>(publisher, swarm::dds::kAreaTileTopic,
                                                           swarm::dds::kStateWriterProfile)),
              nullptr);
    ASSERT_FALSE(made.status());
    EXPECT_NE(made.status().error().find("swarm.first.missing"), std::string::npos) << made.status().error();
}

}  // namespace
