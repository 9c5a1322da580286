/* A third-party DDS participant in a swarm-dvf run: Eclipse Cyclone DDS, with types that Cyclone's own idlc
 * generated from idl/swarm_msgs.idl. It reads the telemetry topic and the beacon topics of a block of cells
 * for a while, then prints what it heard on one line:
 *
 *   telemetry_samples=N telemetry_agents=K beacon_samples=M beacon_agents=L bad_samples=B
 *
 * where the agent counts are distinct agent ids and bad_samples counts beacons with positions that are not
 * finite numbers (a decoding mismatch shows there first). Exit 0 once it has heard at least one sample of
 * each, 1 otherwise, 2 on bad arguments or when Cyclone refuses an entity (e.g. a topic name it rejects).
 *
 *   cyclone_reader DOMAIN SECONDS MAX_CELL   (cells -1..MAX_CELL in x and y; see swarm::dds::beaconTopic)
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dds/dds.h"
#include "swarm_msgs.h"

enum { kMaxAgents = 1000, kMaxCells = 64, kBatch = 64 };

typedef struct {
    long long samples;
    int agents;
    unsigned char heard[kMaxAgents];
} Tally;

static void count(Tally* tally, unsigned agentId) {
    tally->samples++;
    if (agentId < kMaxAgents && !tally->heard[agentId]) {
        tally->heard[agentId] = 1;
        tally->agents++;
    }
}

static int parseInt(const char* text, long lo, long hi, long* out) {
    char* end = NULL;
    const long v = strtol(text, &end, 10);
    if (end == text || *end != '\0' || v < lo || v > hi) {
        return 0;
    }
    *out = v;
    return 1;
}

/* swarm::dds::beaconTopic: a negative coordinate is written with 'm'. */
static void beaconTopicName(int x, int y, char* out, size_t size) {
    char xs[16];
    char ys[16];
    snprintf(xs, sizeof xs, x < 0 ? "m%d" : "%d", x < 0 ? -x : x);
    snprintf(ys, sizeof ys, y < 0 ? "m%d" : "%d", y < 0 ? -y : y);
    snprintf(out, size, "swarm/beacon/cell_%s_%s", xs, ys);
}

/* Every topic's QoS must be compatible with the swarm's writers (docs/dds.md, third-party readers):
 * a best-effort, volatile reader matches both the best-effort beacons and the reliable telemetry. */
static dds_entity_t makeReader(dds_entity_t participant, const dds_topic_descriptor_t* type, const char* name) {
    const dds_entity_t topic = dds_create_topic(participant, type, name, NULL, NULL);
    if (topic < 0) {
        fprintf(stderr, "cyclone_reader: topic %s: %s\n", name, dds_strretcode(topic));
        return topic;
    }
    dds_qos_t* qos = dds_create_qos();
    dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
    const dds_entity_t reader = dds_create_reader(participant, topic, qos, NULL);
    dds_delete_qos(qos);
    if (reader < 0) {
        fprintf(stderr, "cyclone_reader: reader of %s: %s\n", name, dds_strretcode(reader));
    }
    return reader;
}

int main(int argc, char** argv) {
    long domain = 0;
    long seconds = 0;
    long maxCell = 0;
    if (argc != 4 || !parseInt(argv[1], 0, 232, &domain) || !parseInt(argv[2], 1, 600, &seconds) ||
        !parseInt(argv[3], 0, kMaxCells - 2, &maxCell)) {
        fprintf(stderr, "usage: cyclone_reader DOMAIN(0..232) SECONDS(1..600) MAX_CELL(0..%d)\n", kMaxCells - 2);
        return 2;
    }
    const dds_entity_t participant = dds_create_participant((dds_domainid_t)domain, NULL, NULL);
    if (participant < 0) {
        fprintf(stderr, "cyclone_reader: participant: %s\n", dds_strretcode(participant));
        return 2;
    }
    const dds_entity_t telemetryReader = makeReader(participant, &swarm_msg_Telemetry_desc, "swarm/telemetry");
    dds_entity_t beaconReaders[kMaxCells * kMaxCells];
    int beaconReaderCount = 0;
    int failed = telemetryReader < 0;
    for (int y = -1; y <= maxCell && !failed; ++y) {
        for (int x = -1; x <= maxCell && !failed; ++x) {
            char name[64];
            beaconTopicName(x, y, name, sizeof name);
            beaconReaders[beaconReaderCount] = makeReader(participant, &swarm_msg_Beacon_desc, name);
            failed = beaconReaders[beaconReaderCount++] < 0;
        }
    }
    if (failed) {
        dds_delete(participant);
        return 2;
    }

    Tally telemetry = {0};
    Tally beacons = {0};
    long long bad = 0;
    void* samples[kBatch];
    dds_sample_info_t infos[kBatch];
    const dds_time_t until = dds_time() + DDS_SECS(seconds);
    while (dds_time() < until) {
        memset(samples, 0, sizeof samples);
        const int n = dds_take(telemetryReader, samples, infos, kBatch, kBatch);
        for (int i = 0; i < n; ++i) {
            if (infos[i].valid_data) {
                count(&telemetry, ((const swarm_msg_Telemetry*)samples[i])->agent_id);
            }
        }
        if (n > 0) {
            dds_return_loan(telemetryReader, samples, n);
        }
        for (int r = 0; r < beaconReaderCount; ++r) {
            memset(samples, 0, sizeof samples);
            const int m = dds_take(beaconReaders[r], samples, infos, kBatch, kBatch);
            for (int i = 0; i < m; ++i) {
                if (!infos[i].valid_data) {
                    continue;
                }
                const swarm_msg_Beacon* b = (const swarm_msg_Beacon*)samples[i];
                if (isfinite(b->x) && isfinite(b->y)) {
                    count(&beacons, b->agent_id);
                } else {
                    bad++;
                }
            }
            if (m > 0) {
                dds_return_loan(beaconReaders[r], samples, m);
            }
        }
        dds_sleepfor(DDS_MSECS(50));
    }
    printf("telemetry_samples=%lld telemetry_agents=%d beacon_samples=%lld beacon_agents=%d bad_samples=%lld\n",
           telemetry.samples, telemetry.agents, beacons.samples, beacons.agents, bad);
    dds_delete(participant);
    return telemetry.samples > 0 && beacons.samples > 0 ? 0 : 1;
}
