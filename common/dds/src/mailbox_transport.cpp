#include "mailbox_transport.hpp"

#include <fastdds/rtps/common/PortParameters.h>
#include <fastrtps/utils/IPLocator.h>
#include <pthread.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <utility>

namespace swarm::dds {

namespace rtps = eprosima::fastrtps::rtps;
namespace frtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::IPLocator;

namespace {

long long steadyNs() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

std::array<std::uint8_t, 4> ipv4Of(const rtps::Locator_t& locator) {
    return {locator.address[12], locator.address[13], locator.address[14], locator.address[15]};
}

std::uint32_t packed(const std::array<std::uint8_t, 4>& a) {
    return std::uint32_t{a[0]} << 24 | std::uint32_t{a[1]} << 16 | std::uint32_t{a[2]} << 8 | a[3];
}

/// A participant's user-data unicast port (7400 + 250 * domain + 11 + 2 * participant id with the default
/// port parameters our participants use), not a metatraffic one (… + 10 + 2 * id).
bool isUserDataUnicast(const rtps::Locator_t& locator) {
    if (locator.kind != LOCATOR_KIND_UDPv4 || IPLocator::isMulticast(locator)) {
        return false;
    }
    const rtps::PortParameters ports;
    const std::uint32_t port = locator.port;
    return port >= ports.portBase + ports.offsetd3 &&
           (port - ports.portBase - ports.offsetd3) % ports.participantIDGain == 0;
}

/// The destination locators a message still has to go to over UDP, as Fast DDS's iterator type.
class LocatorRange : public frtps::LocatorsIterator {
  public:
    explicit LocatorRange(std::vector<rtps::Locator_t>::const_iterator at) : at_(at) {}
    LocatorsIterator& operator++() override {
        ++at_;
        return *this;
    }
    bool operator==(const LocatorsIterator& other) const override {
        return at_ == static_cast<const LocatorRange&>(other).at_;
    }
    bool operator!=(const LocatorsIterator& other) const override { return !(*this == other); }
    const rtps::Locator_t& operator*() const override { return *at_; }

  private:
    std::vector<rtps::Locator_t>::const_iterator at_;
};

class MailboxTransport;

struct MailboxTransportDescriptor : public frtps::ChainingTransportDescriptor {
    MailboxTransportDescriptor(std::shared_ptr<frtps::TransportDescriptorInterface> udp,
                               std::shared_ptr<MailboxHub> mailboxes)
        : ChainingTransportDescriptor(std::move(udp)), hub(std::move(mailboxes)) {}
    frtps::TransportInterface* create_transport() const override;
    std::shared_ptr<MailboxHub> hub;
};

class MailboxTransport : public frtps::ChainingTransport {
  public:
    explicit MailboxTransport(const MailboxTransportDescriptor& descriptor)
        : ChainingTransport(descriptor), descriptor_(descriptor), hub_(descriptor.hub) {}

    frtps::TransportDescriptorInterface* get_configuration() override { return &descriptor_; }

    bool OpenInputChannel(const rtps::Locator_t& locator, frtps::TransportReceiverInterface* receiver,
                          std::uint32_t maxMessageSize) override {
        const bool opened = ChainingTransport::OpenInputChannel(locator, receiver, maxMessageSize);
        if (opened) {
            hub_->inputOpened(locator, receiver);
        }
        return opened;
    }
    bool CloseInputChannel(const rtps::Locator_t& locator) override {
        hub_->inputClosed(locator);
        return ChainingTransport::CloseInputChannel(locator);
    }

    bool send(rtps::SenderResource* udp, const rtps::octet* data, std::uint32_t size,
              frtps::LocatorsIterator* begin, frtps::LocatorsIterator* end,
              const std::chrono::steady_clock::time_point& timeout) override {
        thread_local std::vector<rtps::Locator_t> overUdp;
        overUdp.clear();
        for (frtps::LocatorsIterator& at = *begin; at != *end; ++at) {
            if (!hub_->post(*at, data, size)) {
                overUdp.push_back(*at);
            }
        }
        if (overUdp.empty()) {
            return true;
        }
        LocatorRange first(overUdp.cbegin());
        LocatorRange last(overUdp.cend());
        return udp->send(data, size, &first, &last, timeout);
    }

    void receive(frtps::TransportReceiverInterface* next, const rtps::octet* data, std::uint32_t size,
                 const rtps::Locator_t& local, const rtps::Locator_t& remote) override {
        next->OnDataReceived(data, size, local, remote);
    }

  private:
    MailboxTransportDescriptor descriptor_;
    std::shared_ptr<MailboxHub> hub_;
};

frtps::TransportInterface* MailboxTransportDescriptor::create_transport() const {
    return new MailboxTransport(*this);
}

}  // namespace

MailboxHub::MailboxHub(std::array<std::uint8_t, 4> from, bool owns) : from_(from), owns_(owns) {}

MailboxHub::~MailboxHub() {
    stop();
}

void MailboxHub::stop() {
    {
        std::lock_guard<std::mutex> lock(threadMutex_);
        stopping_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) {
        thread_.join();
    }
}

void MailboxHub::drain() {
    processDrains_.store(true, std::memory_order_relaxed);
    deliverWaiting();
}

void MailboxHub::deliverWaiting() {
    std::lock_guard<std::mutex> lock(drainMutex_);
    for (Owned& owned : owned_) {
        rtps::Locator_t remote(LOCATOR_KIND_UDPv4, 0);
        for (const MailedDatagram& d : owned.mailbox.takeAll(scratch_)) {
            IPLocator::setIPv4(remote, d.from[0], d.from[1], d.from[2], d.from[3]);
            owned.receiver->OnDataReceived(reinterpret_cast<const rtps::octet*>(d.bytes.data()),
                                           static_cast<std::uint32_t>(d.bytes.size()), owned.local, remote);
        }
    }
    lastDrainNs_.store(steadyNs(), std::memory_order_relaxed);
}

void MailboxHub::drainUntilStopped() {
    std::unique_lock<std::mutex> lock(threadMutex_);
    while (!stopping_) {
        const long long period =
            processDrains_.load(std::memory_order_relaxed) ? kSafetyNetNs : kJoinPeriodNs;
        const long long dueNs = lastDrainNs_.load(std::memory_order_relaxed) + period;
        const long long nowNs = steadyNs();
        if (nowNs < dueNs) {
            wake_.wait_for(lock, std::chrono::nanoseconds(dueNs - nowNs));
            continue;
        }
        lock.unlock();
        deliverWaiting();
        lock.lock();
    }
}

void MailboxHub::inputOpened(const rtps::Locator_t& local, frtps::TransportReceiverInterface* receiver) {
    if (!owns_ || !isUserDataUnicast(local)) {
        return;
    }
    const std::array<std::uint8_t, 4> address = IPLocator::isAny(local) ? from_ : ipv4Of(local);
    auto made = Mailbox::create(mailboxName(address, local.port), kCapacityBytes);
    if (!made) {
        spdlog::warn("dds: {}; this process receives over UDP only", made.error());
        return;
    }
    {
        std::lock_guard<std::mutex> lock(drainMutex_);
        owned_.push_back({local, receiver, std::move(made).value()});
    }
    std::lock_guard<std::mutex> lock(threadMutex_);
    if (!thread_.joinable() && !stopping_) {
        lastDrainNs_.store(steadyNs(), std::memory_order_relaxed);
        thread_ = std::thread([this] {
            pthread_setname_np(pthread_self(), "swarm-mailbox");  // told apart in /proc and by perf
            drainUntilStopped();
        });
    }
}

void MailboxHub::inputClosed(const rtps::Locator_t& local) {
    std::lock_guard<std::mutex> lock(drainMutex_);
    std::erase_if(owned_, [&](const Owned& o) { return o.local == local; });
}

bool MailboxHub::post(const rtps::Locator_t& destination, const rtps::octet* data, std::uint32_t size) {
    if (!isUserDataUnicast(destination)) {
        return false;
    }
    const std::array<std::uint8_t, 4> address = ipv4Of(destination);
    std::lock_guard<std::mutex> lock(destinationsMutex_);
    Destination& d = destinations_[{packed(address), destination.port}];
    if (!d.sender) {
        const long long nowNs = steadyNs();
        if (nowNs < d.retryAtNs) {
            return false;
        }
        auto opened = MailboxSender::open(mailboxName(address, destination.port));
        if (!opened) {
            // Another host, a container of its own, or a process without mailboxes: look again in a second
            // (a restarted process may have one on the same port).
            d.retryAtNs = nowNs + 1'000'000'000;
            return false;
        }
        d.sender = std::move(opened).value();
    }
    const auto posted = d.sender->post({reinterpret_cast<const std::byte*>(data), size}, from_);
    if (posted == MailboxSender::Posted::Superseded) {
        d.sender.reset();  // the receiver's process is gone; its successor's mailbox is opened next time
        return false;
    }
    return true;
}

std::shared_ptr<frtps::TransportDescriptorInterface> mailboxTransport(
    std::shared_ptr<frtps::TransportDescriptorInterface> udp, std::shared_ptr<MailboxHub> hub) {
    return std::make_shared<MailboxTransportDescriptor>(std::move(udp), std::move(hub));
}

}  // namespace swarm::dds
