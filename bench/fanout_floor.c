// The machine's floor for the beacon pattern, without DDS: one sender process sends, RATE times a second,
// BURST 120-byte UDP datagrams on loopback to each of K receiver processes (one sendto per datagram and
// receiver, as Fast DDS sends a best-effort sample to each matched reader; a burst stands for the
// neighbours that beacon in the same phase of a tick), for SECONDS. Each receiver blocks in recv when its
// socket is empty; with HOLD_MS > 0, after a datagram woke it, it takes what is queued and then waits
// HOLD_MS before it reads on, so that the rest of a burst is taken in one go: the floor of a receiver
// woken once per burst (docs/dds.md, Scale). Prints the CPU of all processes per datagram delivered.
//
//   swarm-fanout-floor RATE K SECONDS [BURST [HOLD_MS]]
//   e.g. swarm-fanout-floor 100 18 5 (one datagram, every one wakes its receiver: the floor)
//        swarm-fanout-floor 10 18 5 18 5 (18 neighbours a tick, taken with one hold-off)
#include <arpa/inet.h>
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

enum { kBasePort = 47000, kMaxReceivers = 512, kDatagramBytes = 120 };

static double cpuSeconds(int who) {
    struct rusage usage;
    getrusage(who, &usage);
    return (double)(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
           (double)(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec) / 1e6;
}

static struct sockaddr_in loopback(int port) {
    struct sockaddr_in address = {0};
    address.sin_family = AF_INET;
    address.sin_port = htons((unsigned short)port);
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    return address;
}

static volatile sig_atomic_t stopped = 0;
static void stop(int signal) {
    (void)signal;
    stopped = 1;
}

// A receiver's life: count datagrams until the parent's SIGTERM, then report the count on `report`.
static void receive(int port, double holdMs, int report) {
    struct sigaction onTerm = {0};
    onTerm.sa_handler = stop;  // no SA_RESTART: the blocked recv returns
    sigaction(SIGTERM, &onTerm, NULL);
    int s = socket(AF_INET, SOCK_DGRAM, 0);
    struct sockaddr_in address = loopback(port);
    if (s < 0 || bind(s, (struct sockaddr*)&address, sizeof address) != 0) {
        _exit(2);
    }
    const long holdNs = (long)(holdMs * 1e6);
    struct timespec hold = {holdNs / 1000000000L, holdNs % 1000000000L};
    char buffer[2048];
    long received = 0;
    while (!stopped) {
        if (recv(s, buffer, sizeof buffer, 0) < 0) {
            if (errno == EINTR) {
                continue;
            }
            _exit(1);
        }
        ++received;
        if (holdMs > 0) {
            // Take what queued, then hold off before sleeping on the socket again.
            while (recv(s, buffer, sizeof buffer, MSG_DONTWAIT) >= 0) {
                ++received;
            }
            nanosleep(&hold, NULL);
        }
    }
    _exit(write(report, &received, sizeof received) == sizeof received ? 0 : 1);
}

int main(int argc, char** argv) {
    if (argc < 4 || argc > 6) {
        fprintf(stderr, "usage: %s RATE K SECONDS [BURST [HOLD_MS]]\n", argv[0]);
        return 2;
    }
    const int rate = atoi(argv[1]);
    const int receivers = atoi(argv[2]);
    const double seconds = atof(argv[3]);
    const int burst = argc >= 5 ? atoi(argv[4]) : 1;
    const double holdMs = argc == 6 ? atof(argv[5]) : 0.0;
    if (rate < 1 || rate > 100000 || receivers < 1 || receivers > kMaxReceivers || !(seconds > 0) ||
        seconds > 600 || burst < 1 || burst > 1000 || !(holdMs >= 0) || holdMs > 1000) {
        fprintf(stderr, "%s: RATE 1..100000, K 1..%d, SECONDS in (0, 600], BURST 1..1000, HOLD_MS 0..1000\n",
                argv[0], kMaxReceivers);
        return 2;
    }
    pid_t kids[kMaxReceivers];
    int reports[kMaxReceivers];
    for (int i = 0; i < receivers; ++i) {
        int pipeEnds[2];
        if (pipe(pipeEnds) != 0) {
            perror("pipe");
            return 1;
        }
        kids[i] = fork();
        if (kids[i] == 0) {
            close(pipeEnds[0]);
            receive(kBasePort + i, holdMs, pipeEnds[1]);
        }
        close(pipeEnds[1]);
        reports[i] = pipeEnds[0];
    }
    usleep(200000);  // every receiver bound
    const double cpuBefore = cpuSeconds(RUSAGE_SELF);
    int s = socket(AF_INET, SOCK_DGRAM, 0);
    char datagram[kDatagramBytes] = {0};
    struct timespec next;
    clock_gettime(CLOCK_MONOTONIC, &next);
    const long periodNs = 1000000000L / rate;
    for (long round = 0; round < (long)(rate * seconds); ++round) {
        for (int b = 0; b < burst; ++b) {
            for (int i = 0; i < receivers; ++i) {
                struct sockaddr_in to = loopback(kBasePort + i);
                sendto(s, datagram, sizeof datagram, 0, (struct sockaddr*)&to, sizeof to);
            }
        }
        next.tv_nsec += periodNs;
        while (next.tv_nsec >= 1000000000L) {
            next.tv_nsec -= 1000000000L;
            ++next.tv_sec;
        }
        clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, NULL);
    }
    usleep(200000 + (long)(holdMs * 1000));  // the last datagrams taken
    long delivered = 0;
    for (int i = 0; i < receivers; ++i) {
        kill(kids[i], SIGTERM);
    }
    for (int i = 0; i < receivers; ++i) {
        long count = 0;
        if (read(reports[i], &count, sizeof count) == sizeof count) {
            delivered += count;
        }
        waitpid(kids[i], NULL, 0);
    }
    const double cpu = cpuSeconds(RUSAGE_SELF) - cpuBefore + cpuSeconds(RUSAGE_CHILDREN);
    printf("fanout floor: %d Hz, %d datagram(s) a round to each of %d receivers for %g s, hold-off %g ms: "
           "%ld of %ld delivered, %.1f us of CPU each\n",
           rate, burst, receivers, seconds, holdMs, delivered, (long)(rate * seconds) * burst * receivers,
           delivered ? 1e6 * cpu / (double)delivered : 0.0);
    return delivered > 0 ? 0 : 1;
}
