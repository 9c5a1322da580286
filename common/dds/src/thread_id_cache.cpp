// Serves syscall(SYS_gettid) from a per-thread cache for every process that links swarm::dds.
//
// Why: Debian builds libfastrtps 2.9.1 with assertions on (no NDEBUG). WriterProxy then asserts, for
// every sequence number of every GAP and HEARTBEAT a reliable reader processes, that the caller holds
// the reader's mutex, by comparing the mutex owner with syscall(SYS_gettid). With a Discovery Server each
// client is sent GAPs over every endpoint announcement in the swarm that does not concern it, so the
// calls grow with the swarm: 100 assembling agents made 832 000 gettid calls a second, 95 % of all their
// system calls, at about 1 µs each under this machine's hypervisor (docs/dds.md, Scale). A thread's id
// never changes, so the kernel is asked once per thread.
//
// How: libfastrtps calls `syscall` through the PLT; a definition in the executable comes first in the
// dynamic symbol lookup, so this one is used, and every other system call number goes on to the C
// library's `syscall` unchanged.
#include <dlfcn.h>
#include <pthread.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cstdarg>

namespace {

using SyscallFunction = long (*)(long, ...);

SyscallFunction libcSyscall() {
    static const auto function = reinterpret_cast<SyscallFunction>(dlsym(RTLD_NEXT, "syscall"));
    return function;
}

thread_local long cachedThreadId = 0;

// After fork() the child's only thread has a new id; the parent's cached one must not survive in it.
[[maybe_unused]] const int kForgetInChild = pthread_atfork(nullptr, nullptr, [] { cachedThreadId = 0; });

}  // namespace

extern "C" long syscall(long number, ...) noexcept {
    if (number == SYS_gettid) {
        if (cachedThreadId == 0) {
            cachedThreadId = libcSyscall()(SYS_gettid);
        }
        return cachedThreadId;
    }
    // The C library's syscall takes six arguments from the registers whatever the caller passed; so do we.
    va_list args;
    va_start(args, number);
    long a[6];
    for (long& arg : a) {
        arg = va_arg(args, long);
    }
    va_end(args);
    return libcSyscall()(number, a[0], a[1], a[2], a[3], a[4], a[5]);
}
