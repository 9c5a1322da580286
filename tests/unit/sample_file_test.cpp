// Samples kept in a file in their CDR encoding: what a restarted monitor reads back (sample_file.hpp).
#include "swarm/dds/sample_file.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "swarm_msgsPubSubTypes.h"
#include "test_support.hpp"

namespace swarm::dds {
namespace {

TEST(SampleFile, ReadsBackEverySampleAsItWasWritten) {
    const std::string path = (test::scratchDir("sample-file") / "monitor.control").string();
    msg::RunControl control;
    control.run_id("run-d5-1");
    control.scenario_text("name: \"x\"\nagents: 3\n");
    control.state(msg::RunState::RUNNING);
    control.failed_agents({2, 7});
    control.rejected_at_world({0, 0, 0, 4, 1, 0, 0});
    msg::RunControl stopped = control;
    stopped.state(msg::RunState::STOPPED);
    ASSERT_TRUE(saveSamples<msg::RunControlPubSubType>({control, stopped}, path));
    const auto back = loadSamples<msg::RunControlPubSubType>(path);
    ASSERT_TRUE(back) << back.error();
    ASSERT_EQ(back.value().size(), 2u);
    EXPECT_EQ(back.value()[0], control);
    EXPECT_EQ(back.value()[1], stopped);
}

TEST(SampleFile, NoFileIsNoSamples) {
    const auto none = loadSamples<msg::TelemetryPubSubType>((test::scratchDir("sample-none") / "x").string());
    ASSERT_TRUE(none) << none.error();
    EXPECT_TRUE(none.value().empty());
}

TEST(SampleFile, AFileCutShortOrOfAnotherKindIsAnErrorNamingIt) {
    const auto dir = test::scratchDir("sample-bad");
    const std::string path = (dir / "monitor.telemetry").string();
    msg::Telemetry t;
    t.agent_id(4);
    ASSERT_TRUE(saveSamples<msg::TelemetryPubSubType>({t}, path));
    const std::string whole = core::readInputFile(path, "x").value();
    std::ofstream(path, std::ios::binary) << whole.substr(0, whole.size() - 3);
    const auto cut = loadSamples<msg::TelemetryPubSubType>(path);
    ASSERT_FALSE(cut);
    EXPECT_NE(cut.error().find("monitor.telemetry: cut short"), std::string::npos) << cut.error();
    std::ofstream(path) << "swarm-world-state 1\n";
    const auto other = loadSamples<msg::TelemetryPubSubType>(path);
    ASSERT_FALSE(other);
    EXPECT_NE(other.error().find("not a sample file"), std::string::npos) << other.error();
}

}  // namespace
}  // namespace swarm::dds
