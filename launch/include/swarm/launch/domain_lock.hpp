#pragma once
/// DDS domain ids held for the length of a run, so that parallel runs on one host never share a domain:
/// an exclusive flock on one file per domain id, removed when the run ends (one file per domain had piled
/// up in /tmp/swarm-dvf-domains).

#include <memory>
#include <string>
#include <vector>

namespace swarm::launch {

/// Where the lock files are: $TMPDIR/swarm-dvf-domains.
std::string defaultDomainLockDir();

/// A lock on one domain id.
class DomainLock {
  public:
    explicit DomainLock(std::string dir) : dir_(std::move(dir)) {}
    ~DomainLock();
    DomainLock(const DomainLock&) = delete;
    DomainLock& operator=(const DomainLock&) = delete;
    /// Takes the lock on `domain`, or says no when another process holds it.
    bool lock(int domain);

  private:
    std::string dir_;
    int fd_ = -1;
    std::string path_;
};

/// Locks on `count` consecutive domain ids (a run whose participant ids run past one domain's ports uses
/// the next domain's too), all or none.
class DomainLease {
  public:
    explicit DomainLease(std::string dir = defaultDomainLockDir()) : dir_(std::move(dir)) {}
    /// first .. first + count - 1, each within 0..dds::kMaxDomainId.
    bool lock(int first, int count);
    /// The first free span of `count` in 1..kMaxDomainId, the search starting at one derived from `salt`
    /// (the pid) so that simultaneous runs rarely race for the same ids.
    bool lockAnyFree(int count, int salt);
    /// The first domain id held (valid after a lock that succeeded).
    int first() const { return first_; }

  private:
    std::string dir_;
    std::vector<std::unique_ptr<DomainLock>> locks_;
    int first_ = -1;
};

}  // namespace swarm::launch
