#include "swarm/launch/domain_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>

#include "swarm/dds/node.hpp"

namespace swarm::launch {

namespace fs = std::filesystem;

std::string defaultDomainLockDir() {
    return (fs::temp_directory_path() / "swarm-dvf-domains").string();
}

DomainLock::~DomainLock() {
    if (fd_ >= 0) {
        ::unlink(path_.c_str());  // while still holding the lock: see lock()
        close(fd_);
    }
}

bool DomainLock::lock(int domain) {
    std::error_code ec;
    fs::create_directories(dir_, ec);
    const std::string path = (fs::path(dir_) / (std::to_string(domain) + ".lock")).string();
    // The holder before us may remove the file between our open() and our flock(): we would then hold
    // a lock on a file nobody else can find. So the lock counts only if the path still names the file
    // we locked; otherwise try again with the file now at the path.
    for (int attempt = 0; attempt < 3; ++attempt) {
        const int fd = open(path.c_str(), O_RDWR | O_CREAT, 0666);
        if (fd < 0) {
            return false;
        }
        if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
            close(fd);
            return false;
        }
        struct stat locked {};
        struct stat atPath {};
        if (fstat(fd, &locked) == 0 && stat(path.c_str(), &atPath) == 0 && locked.st_dev == atPath.st_dev &&
            locked.st_ino == atPath.st_ino) {
            fd_ = fd;
            path_ = path;
            return true;
        }
        close(fd);
    }
    return false;
}

bool DomainLease::lock(int first, int count) {
    locks_.clear();
    first_ = -1;
    if (first < 0 || count < 1 || first + count - 1 > dds::kMaxDomainId) {
        return false;
    }
    for (int d = first; d < first + count; ++d) {
        locks_.push_back(std::make_unique<DomainLock>(dir_));
        if (!locks_.back()->lock(d)) {
            locks_.clear();
            return false;
        }
    }
    first_ = first;
    return true;
}

bool DomainLease::lockAnyFree(int count, int salt) {
    for (int k = 0; k < dds::kMaxDomainId; ++k) {
        if (lock(1 + (salt + k) % dds::kMaxDomainId, count)) {
            return true;
        }
    }
    return false;
}

}  // namespace swarm::launch
