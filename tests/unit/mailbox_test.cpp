#include "swarm/dds/mailbox.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>

namespace {

using swarm::dds::Mailbox;
using swarm::dds::MailboxSender;

constexpr std::array<std::uint8_t, 4> kFrom{127, 0, 0, 1};

std::span<const std::byte> bytesOf(const std::string& text) {
    return {reinterpret_cast<const std::byte*>(text.data()), text.size()};
}

std::string textOf(std::span<const std::byte> bytes) {
    return {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
}

/// A name of this test process's own, so that parallel test runs never share a mailbox.
std::string testName(const std::string& what) {
    return "/" + std::string(swarm::dds::kMailboxPrefix) + "test-" + std::to_string(getpid()) + "-" + what;
}

TEST(Mailbox, NamesTheLocatorItReceivesOn) {
    EXPECT_EQ(swarm::dds::mailboxName({127, 0, 0, 1}, 7661), "/swarm-mailbox-127.0.0.1-7661");
}

TEST(Mailbox, TheOwnerTakesWhatSendersPostedInTheirOrderAndThenNothing) {
    auto box = Mailbox::create(testName("order"), 4096);
    ASSERT_TRUE(box) << box.error();
    auto sender = MailboxSender::open(testName("order"));
    ASSERT_TRUE(sender) << sender.error();
    EXPECT_EQ(sender.value().post(bytesOf("first"), kFrom), MailboxSender::Posted::Yes);
    EXPECT_EQ(sender.value().post(bytesOf("second, longer"), {10, 0, 0, 7}), MailboxSender::Posted::Yes);

    std::vector<std::byte> scratch;
    const auto taken = box.value().takeAll(scratch);
    ASSERT_EQ(taken.size(), 2u);
    EXPECT_EQ(textOf(taken[0].bytes), "first");
    EXPECT_EQ(taken[0].from, kFrom);
    EXPECT_EQ(textOf(taken[1].bytes), "second, longer");
    EXPECT_EQ(taken[1].from, (std::array<std::uint8_t, 4>{10, 0, 0, 7}));
    EXPECT_TRUE(box.value().takeAll(scratch).empty());
}

TEST(Mailbox, AFullMailboxRefusesAndCountsUntilItsOwnerEmptiesIt) {
    auto box = Mailbox::create(testName("full"), 64);
    ASSERT_TRUE(box) << box.error();
    auto sender = MailboxSender::open(testName("full"));
    ASSERT_TRUE(sender) << sender.error();
    const std::string datagram(40, 'x');  // with its record header, one fits in 64 bytes and two do not
    EXPECT_EQ(sender.value().post(bytesOf(datagram), kFrom), MailboxSender::Posted::Yes);
    EXPECT_EQ(sender.value().post(bytesOf(datagram), kFrom), MailboxSender::Posted::Full);
    EXPECT_EQ(box.value().counts().refusedFull, 1u);
    EXPECT_EQ(box.value().counts().posted, 1u);
    std::vector<std::byte> scratch;
    EXPECT_EQ(box.value().takeAll(scratch).size(), 1u);
    EXPECT_EQ(sender.value().post(bytesOf(datagram), kFrom), MailboxSender::Posted::Yes);
}

TEST(Mailbox, TheHostsMailboxesAreListedWithWhatTheyCarried) {
    auto box = Mailbox::create(testName("listed"), 4096);
    ASSERT_TRUE(box) << box.error();
    auto sender = MailboxSender::open(testName("listed"));
    ASSERT_TRUE(sender) << sender.error();
    ASSERT_EQ(sender.value().post(bytesOf("one"), kFrom), MailboxSender::Posted::Yes);
    ASSERT_EQ(sender.value().post(bytesOf("two"), kFrom), MailboxSender::Posted::Yes);
    const auto all = swarm::dds::mailboxesOnThisHost();
    const auto it =
        std::find_if(all.begin(), all.end(), [](const auto& c) { return c.name == testName("listed"); });
    ASSERT_NE(it, all.end());
    EXPECT_EQ(it->posted, 2u);
    EXPECT_EQ(it->refusedFull, 0u);
}

TEST(Mailbox, ThereIsNoneToOpenWhereNobodyMadeOneOrAfterItsOwnerWent) {
    EXPECT_FALSE(MailboxSender::open(testName("never")));
    { auto box = Mailbox::create(testName("gone"), 256); }
    EXPECT_FALSE(MailboxSender::open(testName("gone")));
}

TEST(Mailbox, ASenderOfAReplacedMailboxIsToldSoAndTheNewOneIsReadByItsNewOwner) {
    auto first = Mailbox::create(testName("replaced"), 256);
    ASSERT_TRUE(first) << first.error();
    auto sender = MailboxSender::open(testName("replaced"));
    ASSERT_TRUE(sender) << sender.error();
    // A process that took the same port after the first owner was taken for dead.
    auto second = Mailbox::create(testName("replaced"), 256);
    ASSERT_TRUE(second) << second.error();
    EXPECT_EQ(sender.value().post(bytesOf("late"), kFrom), MailboxSender::Posted::Superseded);
    auto reopened = MailboxSender::open(testName("replaced"));
    ASSERT_TRUE(reopened) << reopened.error();
    EXPECT_EQ(reopened.value().post(bytesOf("to the new one"), kFrom), MailboxSender::Posted::Yes);
    std::vector<std::byte> scratch;
    const auto taken = second.value().takeAll(scratch);
    ASSERT_EQ(taken.size(), 1u);
    EXPECT_EQ(textOf(taken[0].bytes), "to the new one");
    // The first owner, going, leaves the name to the second.
    { Mailbox gone = std::move(first).value(); }
    EXPECT_TRUE(MailboxSender::open(testName("replaced")));
}

TEST(Mailbox, SendersInOtherProcessesPostWithoutLosingOrTearingARecord) {
    const std::string name = testName("processes");  // here: a child's pid is another
    auto box = Mailbox::create(name, 1 << 16);
    ASSERT_TRUE(box) << box.error();
    constexpr int kProcesses = 4;
    constexpr int kEach = 100;
    for (int p = 0; p < kProcesses; ++p) {
        if (fork() == 0) {
            auto sender = MailboxSender::open(name);
            for (int i = 0; sender && i < kEach; ++i) {
                const std::string text = std::to_string(p) + ":" + std::to_string(i);
                if (sender.value().post(bytesOf(text), kFrom) != MailboxSender::Posted::Yes) {
                    _exit(2);
                }
            }
            _exit(sender ? 0 : 1);
        }
    }
    for (int p = 0; p < kProcesses; ++p) {
        int status = 0;
        wait(&status);
        EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    }
    std::vector<std::byte> scratch;
    const auto taken = box.value().takeAll(scratch);
    ASSERT_EQ(taken.size(), static_cast<std::size_t>(kProcesses * kEach));
    std::vector<int> next(kProcesses, 0);  // each sender's records arrive whole and in its order
    for (const auto& d : taken) {
        const std::string text = textOf(d.bytes);
        const int p = std::stoi(text.substr(0, text.find(':')));
        EXPECT_EQ(text, std::to_string(p) + ":" + std::to_string(next[p]));
        ++next[p];
    }
}

}  // namespace
