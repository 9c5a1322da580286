// `swarm run --secure` (docs/security.md): a secured run converges as a plain one does; a participant
// without a certificate, or with one of another CA, gets nothing and stops nothing; an agent's certificate
// cannot write run control. Each test on its own DDS domain.
#include "swarm/dds/security.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <regex>

#include "swarm/dds/node.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm/launch/security_kit.hpp"
#include "swarm_msgsPubSubTypes.h"
#include "test_processes.hpp"

using namespace swarm_test;
namespace msg = swarm::msg;

namespace {

/// The string after "key": " in summary.json text.
std::string jsonString(const std::string& json, const std::string& key) {
    std::smatch m;
    return std::regex_search(json, m, std::regex("\"" + key + "\": \"([^\"]*)\"")) ? m[1].str() : "";
}

mode_t modeOf(const fs::path& path) {
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0 ? (st.st_mode & 0777) : 0;
}

/// A participant on the run's domain that listens to the telemetry and beacons (the topic of all beacons and
/// every cell's) and, once a second, tells
/// the swarm to stop. `securityDir` empty: no certificate at all.
class Outsider {
  public:
    Outsider(int domain, const std::string& name, const std::string& securityDir) {
        swarm::dds::NetworkOptions network;
        network.domain = domain;
        network.qosFile = kSource + "/common/dds/swarm_qos.xml";
        if (!securityDir.empty()) {
            network.securityDir = securityDir;
        }
        auto created = swarm::dds::Node::create(network, name);
        EXPECT_TRUE(created) << created.error();
        if (!created) {
            return;
        }
        node_ = std::move(created).value();
        auto* subscriber = node_->subscriber();
        // What its permissions refuse stays nullptr.
        swarm::dds::EndpointBatch made;
        telemetry_ = made(node_->readerOn<msg::TelemetryPubSubType>(subscriber, swarm::dds::kTelemetryTopic,
                                                                    swarm::dds::kEventReaderProfile));
        beacons_.push_back(made(node_->readerOn<msg::BeaconPubSubType>(
            subscriber, swarm::dds::kAllBeaconsTopic, swarm::dds::kBeaconReaderProfile)));
        for (int cy = -1; cy <= 5; ++cy) {
            for (int cx = -1; cx <= 5; ++cx) {
                beacons_.push_back(made(node_->readerOn<msg::BeaconPubSubType>(
                    subscriber, swarm::dds::beaconTopic(cx, cy), swarm::dds::kBeaconReaderProfile)));
            }
        }
        control_ = made(node_->writerOn<msg::RunControlPubSubType>(
            node_->publisher(), swarm::dds::kRunControlTopic, swarm::dds::kStateWriterProfile));
    }
    /// Whether it has the readers (listens) and the writer (stops) its permissions, if any, allow.
    bool listens() const {
        return node_ && telemetry_ &&
               std::any_of(beacons_.begin(), beacons_.end(), [](auto* r) { return r; });
    }
    bool stops() const { return node_ && control_; }

    /// For `seconds`: a STOPPED each second, and every sample heard counted.
    std::size_t listenAndStop(int seconds) {
        std::size_t heard = 0;
        for (int s = 0; s < seconds * 10; ++s) {
            if (s % 10 == 0 && control_ != nullptr) {
                msg::RunControl stop;
                stop.state(msg::RunState::STOPPED);
                control_->write(&stop);
            }
            if (telemetry_ != nullptr) {
                swarm::dds::takeAll<msg::Telemetry>(telemetry_, [&](const auto&, const auto&) { ++heard; });
            }
            for (auto* reader : beacons_) {
                if (reader != nullptr) {
                    swarm::dds::takeAll<msg::Beacon>(reader, [&](const auto&, const auto&) { ++heard; });
                }
            }
            std::this_thread::sleep_for(100ms);
        }
        return heard;
    }

  private:
    std::unique_ptr<swarm::dds::Node> node_;
    eprosima::fastdds::dds::DataReader* telemetry_ = nullptr;
    std::vector<eprosima::fastdds::dds::DataReader*> beacons_;
    eprosima::fastdds::dds::DataWriter* control_ = nullptr;
};

}  // namespace

TEST(Security, ASecuredRunConvergesAsThePlainOneDoesAndLeavesNoKeys) {
    const fs::path dir = scratch("secure");
    const fs::path run = dir / "run";
    const pid_t pid = spawnSwarm({"run", "circle", "--agents", "12", "--domain", "81", "--secure", "--out",
                                  run.string(), "--quiet", "--max-seconds", "120"},
                                 dir / "swarm.log");
    std::string log;
    ASSERT_TRUE(waitForLine(run / "logs" / "world.log", std::regex("tick 0 in"), 60s, log)) << log;
    EXPECT_EQ(modeOf(run / "keys"), 0700u);
    EXPECT_EQ(modeOf(run / "keys" / "ca.key"), 0600u);
    EXPECT_EQ(modeOf(run / "keys" / "agent-3.key"), 0600u);
    EXPECT_EQ(waitFor(pid, 90s), 0) << readAll(dir / "swarm.log");
    const std::string summary = readAll(run / "summary.json");
    EXPECT_EQ(jsonString(summary, "security"), "dds-security") << summary;
    EXPECT_EQ(jsonNumber(summary, "alive"), 12) << summary;
    EXPECT_FALSE(std::isnan(jsonNumber(summary, "convergence_tick"))) << summary;
    // The plain run with this seed: 36.31 % (swarm sim 36.32 %), from 34.7 % at tick 0. A secured beacon
    // comes about a tick later (age 119 ms at the agents against 100 ms ticks), so the robots decide on older
    // neighbours and end elsewhere: 37.42 % in one CI run. Within 3 points, as any distributed run against
    // the simulator (SwarmRun, five controllers), and moved at least half as far as the plain run (58.8
    // cells; the secured one 68.6).
    EXPECT_NEAR(jsonNumber(summary, "coverage_rate"), 0.3632, 0.03) << summary;
    EXPECT_GT(jsonNumber(summary, "total_distance"), 29.0) << summary;
    EXPECT_FALSE(fs::exists(run / "keys"));
    EXPECT_TRUE(processesWith({"--domain 81"}).empty());
}

TEST(Security, OutsidersHearNothingAndStopNothingAndAnAgentCertificateCannotWriteRunControl) {
    const fs::path dir = scratch("secure-outsiders");
    const fs::path run = dir / "run";
    // Room for an agent whose handshake Fast DDS lost to join again (at 8 s) and be heard before the tick
    // limit: at 150 ticks, one such agent was still unheard at the end (1 run of 5, docs/security.md).
    const pid_t pid = spawnSwarm({"run", "circle", "--agents", "12", "--domain", "82", "--secure", "--out",
                                  run.string(), "--quiet", "--max-seconds", "120", "--max-ticks", "300"},
                                 dir / "swarm.log");
    std::string log;
    ASSERT_TRUE(waitForLine(run / "logs" / "world.log", std::regex("tick 0 in"), 60s, log)) << log;

    // An agent's own certificate: it may beacon, but Access-Permissions refuses it a run-control writer.
    {
        swarm::dds::NetworkOptions network;
        network.domain = 82;
        network.qosFile = kSource + "/common/dds/swarm_qos.xml";
        network.securityDir = (run / "keys").string();
        auto agent = swarm::dds::Node::create(network, "agent-3");
        ASSERT_TRUE(agent) << agent.error();
        auto* publisher = agent.value()->publisher();
        EXPECT_TRUE(agent.value()
                        ->writerOn<msg::BeaconPubSubType>(publisher, swarm::dds::beaconTopic(0, 0),
                                                          swarm::dds::kBeaconWriterProfile)
                        .ok());
        EXPECT_FALSE(agent.value()
                         ->writerOn<msg::RunControlPubSubType>(publisher, swarm::dds::kRunControlTopic,
                                                               swarm::dds::kStateWriterProfile)
                         .ok());
    }
    // No certificate at all; and certificates of a CA of its own as the world (to stop the run) and as the
    // monitor (to listen), each with the permissions that CA signed for the role.
    const fs::path otherKeys = dir / "other-ca";
    ASSERT_TRUE(swarm::launch::makeSecurityKit(otherKeys.string(), 82, {"world", "monitor"}));
    Outsider plain(82, "outsider", "");
    Outsider forgedWorld(82, "world", otherKeys.string());
    Outsider forgedMonitor(82, "monitor", otherKeys.string());
    ASSERT_TRUE(plain.listens() && plain.stops());
    ASSERT_TRUE(forgedWorld.stops());
    ASSERT_TRUE(forgedMonitor.listens());
    EXPECT_EQ(plain.listenAndStop(4), 0u);
    forgedWorld.listenAndStop(2);
    EXPECT_EQ(forgedMonitor.listenAndStop(4), 0u);

    EXPECT_EQ(waitFor(pid, 90s), 0) << readAll(dir / "swarm.log");
    const std::string summary = readAll(run / "summary.json");
    EXPECT_EQ(jsonNumber(summary, "alive"), 12) << summary;
    EXPECT_FALSE(std::isnan(jsonNumber(summary, "convergence_tick"))) << "the run was not stopped";
    EXPECT_EQ(jsonNumber(summary, "foreign_state"), 0) << "nothing of theirs even reached the swarm";
}
