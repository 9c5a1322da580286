#include <gtest/gtest.h>

#include "swarm/dds/security.hpp"
#include "swarm/dds/topics.hpp"

using namespace swarm::dds;

TEST(SecurityDocuments, EachProcessNameHasItsRoleAndNothingElseHasOne) {
    EXPECT_EQ(roleOf("world"), Role::World);
    EXPECT_EQ(roleOf("monitor"), Role::Monitor);
    EXPECT_EQ(roleOf("agent-17"), Role::Agent);
    EXPECT_EQ(roleOf("agent"), Role::Agent) << "shared by a container swarm's agents";
    EXPECT_FALSE(roleOf("agent-"));
    EXPECT_FALSE(roleOf("agent-1x"));
    EXPECT_FALSE(roleOf("intruder"));
}

TEST(SecurityDocuments, OnlyTheWorldMayPublishRunControlAndTheMonitorPublishesNothing) {
    const std::string world = permissionsXml("world", Role::World, 7);
    const std::string agent = permissionsXml("agent-3", Role::Agent, 7);
    const std::string monitor = permissionsXml("monitor", Role::Monitor, 7);
    const auto published = [](const std::string& xml) {
        const auto begin = xml.find("<publish>");
        return begin == std::string::npos ? std::string() : xml.substr(begin, xml.find("</publish>") - begin);
    };
    EXPECT_NE(published(world).find(kRunControlTopic), std::string::npos);
    EXPECT_NE(published(world).find(kAreaTileTopic), std::string::npos);
    EXPECT_EQ(published(agent).find(kRunControlTopic), std::string::npos);
    EXPECT_EQ(published(agent).find(kAreaTileTopic), std::string::npos);
    EXPECT_NE(published(agent).find("swarm/beacon/*"), std::string::npos);
    EXPECT_EQ(published(monitor), "");
    for (const std::string& xml : {world, agent, monitor}) {
        EXPECT_NE(xml.find("<default>DENY</default>"), std::string::npos);
        EXPECT_NE(xml.find("<min>7</min><max>7</max>"), std::string::npos);
    }
    EXPECT_NE(agent.find("<subject_name>CN=agent-3,O=swarm-dvf</subject_name>"), std::string::npos);
}

TEST(SecurityDocuments, AgentsReadTheCellsAndOnlyTheMonitorReadsEveryBeacon) {
    const auto subscribed = [](const std::string& xml) {
        const auto begin = xml.find("<subscribe>");
        return xml.substr(begin, xml.find("</subscribe>") - begin);
    };
    const std::string agent = subscribed(permissionsXml("agent-3", Role::Agent, 7));
    const std::string monitor = subscribed(permissionsXml("monitor", Role::Monitor, 7));
    EXPECT_NE(agent.find("<topic>swarm/beacon/cell_*</topic>"), std::string::npos) << agent;
    EXPECT_EQ(agent.find(kAllBeaconsTopic), std::string::npos) << agent;
    EXPECT_NE(monitor.find(std::string("<topic>") + kAllBeaconsTopic + "</topic>"), std::string::npos)
        << monitor;
    EXPECT_EQ(monitor.find("cell_"), std::string::npos) << monitor;
}

TEST(SecurityDocuments, TheGovernanceAdmitsNoUnauthenticatedParticipantAndEncryptsEveryTopic) {
    const std::string g = governanceXml(7);
    EXPECT_NE(g.find("<allow_unauthenticated_participants>false</allow_unauthenticated_participants>"),
              std::string::npos);
    EXPECT_NE(g.find("<topic_expression>*</topic_expression>"), std::string::npos);
    EXPECT_NE(g.find("<data_protection_kind>ENCRYPT</data_protection_kind>"), std::string::npos);
    EXPECT_NE(g.find("<enable_write_access_control>true</enable_write_access_control>"), std::string::npos);
}

TEST(SecurityDocuments, PropertiesNameTheProcesssOwnFilesByAbsoluteFileUri) {
    const auto properties = securityProperties("/run/keys", "agent-3");
    const auto value = [&](const std::string& name) {
        for (const auto& [n, v] : properties) {
            if (n == name) {
                return v;
            }
        }
        return std::string();
    };
    EXPECT_EQ(value("dds.sec.auth.plugin"), "builtin.PKI-DH");
    EXPECT_EQ(value("dds.sec.auth.builtin.PKI-DH.identity_certificate"), "file:///run/keys/agent-3.pem");
    EXPECT_EQ(value("dds.sec.auth.builtin.PKI-DH.private_key"), "file:///run/keys/agent-3.key");
    EXPECT_EQ(value("dds.sec.access.builtin.Access-Permissions.permissions"),
              "file:///run/keys/agent-3.permissions.p7s");
    EXPECT_EQ(value("dds.sec.crypto.plugin"), "builtin.AES-GCM-GMAC");
}
