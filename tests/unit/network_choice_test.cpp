#include "swarm/launch/network_choice.hpp"

#include <gtest/gtest.h>

namespace swarm::launch {
namespace {

TEST(NetworkChoice, SmallSwarmsRunOnSharedMemoryWithSimpleDiscovery) {
    const NetworkChoice c = chooseNetwork(kDiscoveryServerFromAgents - 1, std::nullopt, false, false);
    EXPECT_EQ(c.transport, dds::Transport::Shm);
    EXPECT_FALSE(c.discoveryServer);
    EXPECT_TRUE(c.automatic);
}

TEST(NetworkChoice, LargeSwarmsRunOnUdpWithADiscoveryServer) {
    const NetworkChoice c = chooseNetwork(kDiscoveryServerFromAgents, std::nullopt, false, false);
    EXPECT_EQ(c.transport, dds::Transport::Udp);
    EXPECT_TRUE(c.discoveryServer);
    EXPECT_EQ(c.describe(), "udp, discovery server (auto: 50+ agents)");
}

TEST(NetworkChoice, FlagsWinOverTheSwarmsSize) {
    const NetworkChoice c = chooseNetwork(300, dds::Transport::Shm, false, false);
    EXPECT_EQ(c.transport, dds::Transport::Shm);
    EXPECT_FALSE(c.discoveryServer);
    EXPECT_FALSE(c.automatic);
    EXPECT_EQ(c.describe(), "shared memory, simple discovery");
}

TEST(NetworkChoice, ADiscoveryServerFlagAloneMeansUdp) {
    const NetworkChoice c = chooseNetwork(5, std::nullopt, true, false);
    EXPECT_EQ(c.transport, dds::Transport::Udp);
    EXPECT_TRUE(c.discoveryServer);
}

TEST(NetworkChoice, NetworkNamespacesAlwaysRunUdp) {
    const NetworkChoice c = chooseNetwork(300, std::nullopt, false, true);
    EXPECT_EQ(c.transport, dds::Transport::Udp);
    EXPECT_FALSE(c.discoveryServer);
}

}  // namespace
}  // namespace swarm::launch
