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

TEST(NetworkChoice, LargeSwarmsRunOnUdpWithMailboxesAndADiscoveryServer) {
    const NetworkChoice c = chooseNetwork(kDiscoveryServerFromAgents, std::nullopt, false, false);
    EXPECT_EQ(c.transport, dds::Transport::Udp);
    EXPECT_TRUE(c.discoveryServer);
    EXPECT_TRUE(c.mailboxes);
    EXPECT_EQ(c.describe(), "udp with mailboxes, discovery server (auto: 50+ agents)");
}

TEST(NetworkChoice, MailboxesMeanUdpAndLeaveDiscoveryToTheSwarmsSize) {
    const NetworkChoice small = chooseNetwork(12, std::nullopt, false, false, true);
    EXPECT_EQ(small.transport, dds::Transport::Udp);
    EXPECT_TRUE(small.mailboxes);
    EXPECT_FALSE(small.discoveryServer);
    EXPECT_EQ(small.describe(), "udp with mailboxes, simple discovery (auto: under 50 agents)");
    const NetworkChoice withServer = chooseNetwork(12, std::nullopt, true, false, true);
    EXPECT_TRUE(withServer.mailboxes);
    EXPECT_TRUE(withServer.discoveryServer);
}

TEST(NetworkChoice, AnExplicitUdpIsPlainUdpUnlessMailboxesAreAskedFor) {
    EXPECT_FALSE(chooseNetwork(300, dds::Transport::Udp, false, false).mailboxes);
    EXPECT_FALSE(chooseNetwork(300, std::nullopt, true, false).mailboxes);
    EXPECT_TRUE(chooseNetwork(300, dds::Transport::Udp, false, false, true).mailboxes);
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
    EXPECT_FALSE(c.mailboxes) << "shared memory would bypass the kernel between the hosts";
}

}  // namespace
}  // namespace swarm::launch
