// common/dds/src/thread_id_cache.cpp replaces the C library's syscall() in every binary that links
// swarm::dds, this one included: it must answer gettid for the calling thread only, survive fork(), and
// pass every other system call through unchanged. glibc's gettid() and getpid() wrappers do not go
// through syscall(), so they are the kernel's own answers to compare with.
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <string>
#include <thread>

namespace {

TEST(ThreadIdCache, IsTheSyscallThatSharedLibrariesLikeFastDdsResolve) {
    // The dynamic linker's global lookup is what libfastrtps's PLT entry for syscall gets.
    void* resolved = dlsym(RTLD_DEFAULT, "syscall");
    ASSERT_NE(resolved, nullptr);
    Dl_info where{};
    ASSERT_NE(dladdr(resolved, &where), 0);
    EXPECT_EQ(std::string(where.dli_fname).find("libc.so"), std::string::npos) << where.dli_fname;
}

TEST(ThreadIdCache, SyscallGettidAnswersTheCallingThreadsIdEveryTime) {
    EXPECT_EQ(syscall(SYS_gettid), gettid());
    EXPECT_EQ(syscall(SYS_gettid), gettid());
}

TEST(ThreadIdCache, EachThreadGetsItsOwnId) {
    const long mainId = syscall(SYS_gettid);
    long otherId = 0;
    long otherKernelId = -1;
    std::thread other([&] {
        otherId = syscall(SYS_gettid);
        otherKernelId = gettid();
    });
    other.join();
    EXPECT_EQ(otherId, otherKernelId);
    EXPECT_NE(otherId, mainId);
    EXPECT_EQ(syscall(SYS_gettid), mainId);
}

TEST(ThreadIdCache, AForkedChildGetsItsNewIdNotItsParents) {
    const long parentId = syscall(SYS_gettid);
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        const long id = syscall(SYS_gettid);
        _exit(id == gettid() && id != parentId ? 0 : 1);
    }
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0);
}

TEST(ThreadIdCache, OtherSystemCallsPassThroughWithTheirArguments) {
    EXPECT_EQ(syscall(SYS_getpid), getpid());
    int fds[2];
    ASSERT_EQ(syscall(SYS_pipe2, fds, 0), 0);
    const char byte = 'x';
    EXPECT_EQ(syscall(SYS_write, fds[1], &byte, 1), 1);
    char back = 0;
    EXPECT_EQ(syscall(SYS_read, fds[0], &back, 1), 1);
    EXPECT_EQ(back, 'x');
    EXPECT_EQ(syscall(SYS_close, fds[0]), 0);
    EXPECT_EQ(syscall(SYS_close, fds[1]), 0);
    EXPECT_EQ(syscall(SYS_close, fds[1]), -1);  // already closed: the C library's -1 and errno come back
    EXPECT_EQ(errno, EBADF);
}

}  // namespace
