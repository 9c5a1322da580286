#include "swarm/dds/mailbox.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <utility>

namespace swarm::dds {

namespace {

constexpr std::uint32_t kMagic = 0x53574d42;  // "SWMB"
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kAlign = 8;

/// A record: its header, then `size` bytes, padded to kAlign.
struct RecordHeader {
    std::uint32_t size;
    std::array<std::uint8_t, 4> from;
};

std::size_t recordBytes(std::size_t size) {
    return (sizeof(RecordHeader) + size + kAlign - 1) / kAlign * kAlign;
}

std::string systemError(const std::string& what, const std::string& name) {
    return what + " " + name + ": " + std::strerror(errno);
}

}  // namespace

struct MailboxHeader {
    std::atomic<std::uint32_t> magic;  // written last: a sender never opens a mailbox still being made
    std::uint32_t version;
    std::atomic<std::uint32_t> superseded;
    std::uint32_t capacity;  // bytes of records after the header
    pthread_mutex_t lock;
    std::uint32_t used;  // committed bytes of records; under `lock`
    std::uint64_t refusedFull;
    std::uint64_t posted;
    std::byte* records() { return reinterpret_cast<std::byte*>(this) + sizeof(MailboxHeader); }
};

namespace {

/// Locks the mailbox; a holder that died (a sender killed mid-post) left the committed records whole.
void lock(MailboxHeader* h) {
    if (pthread_mutex_lock(&h->lock) == EOWNERDEAD) {
        pthread_mutex_consistent(&h->lock);
    }
}

MailboxHeader* mapShared(int fd, std::size_t bytes) {
    void* mapped = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
    return mapped == MAP_FAILED ? nullptr : static_cast<MailboxHeader*>(mapped);
}

/// Marks the mailbox a dead process left under `name` superseded, then removes its name.
void supersede(const std::string& name) {
    const int fd = shm_open(name.c_str(), O_RDWR, 0);
    if (fd < 0) {
        return;
    }
    struct stat st {};
    if (fstat(fd, &st) == 0 && static_cast<std::size_t>(st.st_size) >= sizeof(MailboxHeader)) {
        if (MailboxHeader* old = mapShared(fd, sizeof(MailboxHeader))) {
            old->superseded.store(1, std::memory_order_release);
            munmap(old, sizeof(MailboxHeader));
        }
    }
    close(fd);
    shm_unlink(name.c_str());
}

}  // namespace

std::string mailboxName(const std::array<std::uint8_t, 4>& address, std::uint32_t port) {
    return "/" + std::string(kMailboxPrefix) + std::to_string(address[0]) + "." + std::to_string(address[1]) +
           "." + std::to_string(address[2]) + "." + std::to_string(address[3]) + "-" + std::to_string(port);
}

core::Result<Mailbox> Mailbox::create(const std::string& name, std::uint32_t capacityBytes) {
    supersede(name);
    const int fd = shm_open(name.c_str(), O_RDWR | O_CREAT | O_EXCL, 0600);
    if (fd < 0) {
        return core::Error{systemError("cannot make the mailbox", name)};
    }
    const std::size_t bytes = sizeof(MailboxHeader) + capacityBytes;
    MailboxHeader* h = ftruncate(fd, static_cast<off_t>(bytes)) == 0 ? mapShared(fd, bytes) : nullptr;
    if (h == nullptr) {
        const std::string error = systemError("cannot map the mailbox", name);
        close(fd);
        shm_unlink(name.c_str());
        return core::Error{error};
    }
    close(fd);
    h->version = kVersion;
    h->superseded.store(0, std::memory_order_relaxed);
    h->capacity = capacityBytes;
    h->used = 0;
    h->refusedFull = 0;
    h->posted = 0;
    pthread_mutexattr_t attributes;
    pthread_mutexattr_init(&attributes);
    pthread_mutexattr_setpshared(&attributes, PTHREAD_PROCESS_SHARED);
    pthread_mutexattr_setrobust(&attributes, PTHREAD_MUTEX_ROBUST);
    pthread_mutex_init(&h->lock, &attributes);
    pthread_mutexattr_destroy(&attributes);
    h->magic.store(kMagic, std::memory_order_release);
    return Mailbox(name, h, bytes);
}

Mailbox::Mailbox(std::string name, MailboxHeader* header, std::size_t mappedBytes)
    : name_(std::move(name)), header_(header), mappedBytes_(mappedBytes) {}

Mailbox::Mailbox(Mailbox&& other) noexcept
    : name_(std::move(other.name_)),
      header_(std::exchange(other.header_, nullptr)),
      mappedBytes_(other.mappedBytes_) {}

Mailbox& Mailbox::operator=(Mailbox&& other) noexcept {
    if (this != &other) {
        release();
        name_ = std::move(other.name_);
        header_ = std::exchange(other.header_, nullptr);
        mappedBytes_ = other.mappedBytes_;
    }
    return *this;
}

Mailbox::~Mailbox() {
    release();
}

void Mailbox::release() {
    if (header_ == nullptr) {
        return;
    }
    // A process that took the name over after ours was taken for dead owns it now.
    const bool ours = header_->superseded.load(std::memory_order_acquire) == 0;
    munmap(header_, mappedBytes_);
    header_ = nullptr;
    if (ours) {
        shm_unlink(name_.c_str());
    }
}

std::vector<MailedDatagram> Mailbox::takeAll(std::vector<std::byte>& scratch) {
    lock(header_);
    scratch.assign(header_->records(), header_->records() + header_->used);
    header_->used = 0;
    pthread_mutex_unlock(&header_->lock);
    std::vector<MailedDatagram> taken;
    for (std::size_t at = 0; at + sizeof(RecordHeader) <= scratch.size();) {
        RecordHeader record;
        std::memcpy(&record, scratch.data() + at, sizeof record);
        const std::size_t next = at + recordBytes(record.size);
        if (next > scratch.size()) {
            break;  // cannot happen: a record is committed whole
        }
        taken.push_back(
            {std::span<const std::byte>(scratch.data() + at + sizeof record, record.size), record.from});
        at = next;
    }
    return taken;
}

namespace {

MailboxCounts countsOf(const std::string& name, MailboxHeader* h) {
    lock(h);
    MailboxCounts counts{name, h->posted, h->refusedFull};
    pthread_mutex_unlock(&h->lock);
    return counts;
}

}  // namespace

MailboxCounts Mailbox::counts() const {
    return countsOf(name_, header_);
}

std::vector<MailboxCounts> mailboxesOnThisHost() {
    std::vector<MailboxCounts> found;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(kMailboxDir, ec)) {
        const std::string file = entry.path().filename().string();
        if (file.rfind(kMailboxPrefix, 0) != 0) {
            continue;
        }
        const std::string name = "/" + file;
        const int fd = shm_open(name.c_str(), O_RDWR, 0);
        if (fd < 0) {
            continue;
        }
        struct stat st {};
        MailboxHeader* h = nullptr;
        if (fstat(fd, &st) == 0 && static_cast<std::size_t>(st.st_size) >= sizeof(MailboxHeader)) {
            h = mapShared(fd, sizeof(MailboxHeader));
        }
        close(fd);
        if (h != nullptr && h->magic.load(std::memory_order_acquire) == kMagic && h->version == kVersion) {
            found.push_back(countsOf(name, h));
        }
        if (h != nullptr) {
            munmap(h, sizeof(MailboxHeader));
        }
    }
    std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
    return found;
}

core::Result<MailboxSender> MailboxSender::open(const std::string& name) {
    const int fd = shm_open(name.c_str(), O_RDWR, 0);
    if (fd < 0) {
        return core::Error{systemError("no mailbox", name)};
    }
    struct stat st {};
    MailboxHeader* h = nullptr;
    if (fstat(fd, &st) == 0 && static_cast<std::size_t>(st.st_size) > sizeof(MailboxHeader)) {
        h = mapShared(fd, static_cast<std::size_t>(st.st_size));
    }
    close(fd);
    if (h == nullptr) {
        return core::Error{"no mailbox " + name + " (too small to be one)"};
    }
    if (h->magic.load(std::memory_order_acquire) != kMagic || h->version != kVersion ||
        sizeof(MailboxHeader) + h->capacity > static_cast<std::size_t>(st.st_size)) {
        munmap(h, static_cast<std::size_t>(st.st_size));
        return core::Error{"no mailbox " + name + " (not one of this version, or not made yet)"};
    }
    return MailboxSender(h, static_cast<std::size_t>(st.st_size));
}

MailboxSender::MailboxSender(MailboxHeader* header, std::size_t mappedBytes)
    : header_(header), mappedBytes_(mappedBytes) {}

MailboxSender::MailboxSender(MailboxSender&& other) noexcept
    : header_(std::exchange(other.header_, nullptr)), mappedBytes_(other.mappedBytes_) {}

MailboxSender& MailboxSender::operator=(MailboxSender&& other) noexcept {
    if (this != &other) {
        unmap();
        header_ = std::exchange(other.header_, nullptr);
        mappedBytes_ = other.mappedBytes_;
    }
    return *this;
}

MailboxSender::~MailboxSender() {
    unmap();
}

void MailboxSender::unmap() {
    if (header_ != nullptr) {
        munmap(header_, mappedBytes_);
        header_ = nullptr;
    }
}

MailboxSender::Posted MailboxSender::post(std::span<const std::byte> bytes,
                                          const std::array<std::uint8_t, 4>& from) {
    if (header_->superseded.load(std::memory_order_acquire) != 0) {
        return Posted::Superseded;
    }
    const std::size_t need = recordBytes(bytes.size());
    lock(header_);
    if (need > header_->capacity - header_->used) {
        ++header_->refusedFull;
        pthread_mutex_unlock(&header_->lock);
        return Posted::Full;
    }
    std::byte* at = header_->records() + header_->used;
    const RecordHeader record{static_cast<std::uint32_t>(bytes.size()), from};
    std::memcpy(at, &record, sizeof record);
    std::memcpy(at + sizeof record, bytes.data(), bytes.size());
    header_->used += static_cast<std::uint32_t>(need);  // the commit: only now can the owner take it
    ++header_->posted;
    pthread_mutex_unlock(&header_->lock);
    return Posted::Yes;
}

}  // namespace swarm::dds
