#pragma once
/// UDP with mailboxes (docs/dds.md, "Mailboxes"): a Fast DDS transport that chains over UDPv4 and sends each
/// RTPS message to a receiver on this host through that receiver's shared-memory mailbox (dds::Mailbox) when
/// it has one, and over UDP otherwise (another host, a container of its own, a process that has none). A
/// process that owns mailboxes (an agent) has one for each of its participant's user-data unicast locators
/// and takes what waits there when it says (`drain()`, once per tick), so a beacon costs its sender a copy
/// instead of a `sendto` and its receiver no wake-up of its own. Discovery traffic (the metatraffic ports)
/// stays on UDP.

#include <fastdds/rtps/transport/ChainingTransport.h>
#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "swarm/dds/mailbox.hpp"

namespace swarm::dds {

/// A process's mailboxes and its senders' ends of other processes' mailboxes, shared by the transport Fast
/// DDS makes and the Node that asks for the drains.
class MailboxHub {
  public:
    /// `from`: this process's IPv4 address (the interface it uses), given with every datagram it posts.
    /// `owns`: make a mailbox for each user-data unicast input channel (an agent); otherwise only post into
    /// other processes' mailboxes (the world, the monitor), and receive everything over UDP.
    MailboxHub(std::array<std::uint8_t, 4> from, bool owns);
    ~MailboxHub();
    MailboxHub(const MailboxHub&) = delete;
    MailboxHub& operator=(const MailboxHub&) = delete;

    /// Hands every datagram waiting in this process's mailboxes to Fast DDS, in this thread. Once a process
    /// has called it, its own drains are the rule and the hub's thread only a safety net (kSafetyNetNs).
    void drain();
    /// Ends the hub's thread; called before the participant goes, so that no drain runs while it does.
    void stop();

    // The transport's side.
    void inputOpened(const eprosima::fastrtps::rtps::Locator_t& local,
                     eprosima::fastdds::rtps::TransportReceiverInterface* receiver);
    void inputClosed(const eprosima::fastrtps::rtps::Locator_t& local);
    /// True when the message went into `destination`'s mailbox (or was dropped there, the mailbox full).
    bool post(const eprosima::fastrtps::rtps::Locator_t& destination,
              const eprosima::fastrtps::rtps::octet* data, std::uint32_t size);

    /// Until the process drains for itself, the hub's thread drains this often (the join, before tick 0).
    static constexpr long long kJoinPeriodNs = 50'000'000;
    /// Afterwards, it drains when nobody has for this long (a process between runs of its loop).
    static constexpr long long kSafetyNetNs = 500'000'000;
    /// Bytes a mailbox holds (memory is touched only as far as it fills between two drains).
    static constexpr std::uint32_t kCapacityBytes = 1u << 20;

  private:
    struct Owned {
        eprosima::fastrtps::rtps::Locator_t local;
        eprosima::fastdds::rtps::TransportReceiverInterface* receiver;
        Mailbox mailbox;
    };
    struct Destination {
        std::optional<MailboxSender> sender;
        long long retryAtNs = 0;  ///< without a sender: when to look for the mailbox again
    };
    void deliverWaiting();
    void drainUntilStopped();

    const std::array<std::uint8_t, 4> from_;
    const bool owns_;

    std::mutex drainMutex_;  // one drain at a time; guards owned_ and scratch_
    std::vector<Owned> owned_;
    std::vector<std::byte> scratch_;
    std::atomic<long long> lastDrainNs_{0};
    std::atomic<bool> processDrains_{false};

    std::mutex destinationsMutex_;
    std::map<std::pair<std::uint32_t, std::uint32_t>, Destination> destinations_;  // by (IPv4, port)

    std::mutex threadMutex_;
    std::condition_variable wake_;
    bool stopping_ = false;
    std::thread thread_;  // started with the first mailbox
};

/// The transport's descriptor for a participant's QoS: UDP as `udp` describes it, with `hub`'s mailboxes.
std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> mailboxTransport(
    std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> udp,
    std::shared_ptr<MailboxHub> hub);

}  // namespace swarm::dds
