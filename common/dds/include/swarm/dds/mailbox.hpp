#pragma once
/// A shared-memory mailbox of datagrams on one host: its owner takes what is waiting when it chooses (an
/// agent: once per tick), the senders post into it without a system call and without waking the owner. POSIX
/// shared memory only, no DDS: dds::MailboxHub carries RTPS messages through these (docs/dds.md,
/// "Mailboxes").
///
/// The mailbox is a flat buffer behind a process-shared robust mutex: a post appends one record (size, the
/// sender's IPv4 address, the bytes) and commits it by moving the fill mark only once it is whole, so a
/// sender killed while it holds the lock leaves nothing half-written; the owner takes every record and
/// empties the buffer. A new owner of the same name marks the old mailbox superseded before replacing it, so
/// that senders still holding the old one open the new one instead of posting where nobody reads.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "swarm/core/result.hpp"

namespace swarm::dds {

struct MailboxHeader;

/// The name of the mailbox of the UDP locator `address`:`port` ("/swarm-mailbox-127.0.0.1-7661"): a sender
/// finds its receiver's mailbox from the locator DDS would send the datagram to.
std::string mailboxName(const std::array<std::uint8_t, 4>& address, std::uint32_t port);

/// Where a host's mailboxes are (shm_open's names are files there).
inline constexpr const char* kMailboxDir = "/dev/shm";
inline constexpr const char* kMailboxPrefix = "swarm-mailbox-";

/// What one mailbox has carried since it was made.
struct MailboxCounts {
    std::string name;
    std::uint64_t posted = 0;  ///< datagrams senders put in
    std::uint64_t refusedFull =
        0;  ///< datagrams dropped because it was full (as a full socket buffer drops them)
};

/// Every mailbox on this host with its counts (`swarm mailboxes`); one that cannot be read is left out.
std::vector<MailboxCounts> mailboxesOnThisHost();

/// One datagram taken from a mailbox.
struct MailedDatagram {
    std::span<const std::byte> bytes;
    std::array<std::uint8_t, 4> from;  ///< the sender's IPv4 address
};

/// The owner's end: made by its process, emptied by it, removed with it.
class Mailbox {
  public:
    /// Makes the mailbox `name` holding up to `capacityBytes` of records, replacing (and marking superseded)
    /// one a dead process left under that name. Fails with the system's reason.
    static core::Result<Mailbox> create(const std::string& name, std::uint32_t capacityBytes);
    Mailbox(Mailbox&& other) noexcept;
    Mailbox& operator=(Mailbox&& other) noexcept;
    Mailbox(const Mailbox&) = delete;
    ~Mailbox();

    /// Every datagram posted since the last take, in the order they were posted; `scratch` holds their bytes
    /// until the next take.
    std::vector<MailedDatagram> takeAll(std::vector<std::byte>& scratch);
    MailboxCounts counts() const;
    const std::string& name() const { return name_; }

  private:
    Mailbox(std::string name, MailboxHeader* header, std::size_t mappedBytes);
    void release();
    std::string name_;
    MailboxHeader* header_;
    std::size_t mappedBytes_;
};

/// A sender's end of another process's mailbox.
class MailboxSender {
  public:
    enum class Posted { Yes, Full, Superseded };

    /// Opens the mailbox `name`; fails when there is none (its owner has none, or lives on another host or in
    /// a container of its own) or it is not a mailbox of this version.
    static core::Result<MailboxSender> open(const std::string& name);
    MailboxSender(MailboxSender&& other) noexcept;
    MailboxSender& operator=(MailboxSender&& other) noexcept;
    MailboxSender(const MailboxSender&) = delete;
    ~MailboxSender();

    /// Appends the datagram `bytes` from `from`. Full: dropped (counted in the mailbox). Superseded: its
    /// owner's process is gone and another made a mailbox of the same name: open that one.
    Posted post(std::span<const std::byte> bytes, const std::array<std::uint8_t, 4>& from);

  private:
    MailboxSender(MailboxHeader* header, std::size_t mappedBytes);
    void unmap();
    MailboxHeader* header_;
    std::size_t mappedBytes_;
};

}  // namespace swarm::dds
