#!/usr/bin/env bash
# Scale benchmark of the distributed swarm: N agent processes at 10 Hz on one host, R runs per N.
# Each run is `swarm run bench/scale.textproto --agents N` (a radius-95 circle, Table 1 parameters, 200
# ticks) with swarm run's own choice of transport and discovery unless --transport/--discovery-server
# are given. With --density constant the map grows with N instead: a disc of about 283 cells per robot
# (the area per robot of the fixed map at 100 agents), drawn for each N (scripts/make_maps.py --disc).
# Per N it prints how many runs joined every agent (all heard, and all alive at the end), then the median
# and the worst run of: join time (monitor start to every agent heard), steady-state in-range
# delivery, beacon age p99 at the monitor, tick stretch (1 + skipped ticks per agent tick: the agents keep
# the wall clock, so a host that cannot keep up skips ticks instead of running longer), agents alive at
# the end, `lost` events (a robot silent for a second, back or not), host CPU, PSS per agent process,
# and the UDP datagrams the host dropped on full receive buffers (nstat UdpRcvbufErrors). In steady state
# (tick 50 to 5 ticks before the end, read off the monitor's metrics.csv as it is written) it measures the host's CPU per
# in-range beacon an agent received (summary.json's steady_state: everything on the host, discovery, the
# world and the monitor included, over the beacons the agents' perception took) and the UDP datagrams the
# host received per such beacon (nstat UdpInDatagrams, plus those through the agents' mailboxes with
# --mailboxes, `swarm mailboxes`; '-' with shared memory); beside them, the same
# machine's floor for the pattern with plain UDP, measured in the same invocation (swarm-fanout-floor).
# With --robots-per-process K, N counts robots, K to an agent process (docs/design-shared-processes.md):
# the table says the processes apart, PSS is per process, and beside the runs' coverage it prints what
# `swarm sim` gives on the same scenario, seed and ticks.
#
#   bench/distributed_scale.sh [--runs R] [--ticks T] [--density fixed|constant] [--transport shm|udp]
#                              [--discovery-server] [--mailboxes] [--secure] [--robots-per-process K] N ...
#   e.g. bench/distributed_scale.sh --runs 5 100 200 300
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${SWARM_BUILD_DIR:-$root/build}"
swarm="$build/bin/swarm"
runs=3
ticks=200
density=fixed
flags=()
sizes=()
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs="$2"; shift 2 ;;
    --ticks) ticks="$2"; shift 2 ;;
    --transport) flags+=(--transport "$2"); shift 2 ;;
    --discovery-server) flags+=(--discovery-server); shift ;;
    --mailboxes) flags+=(--mailboxes); shift ;;
    --secure) flags+=(--secure); shift ;;
    --robots-per-process) [[ "$2" =~ ^[1-9][0-9]*$ ]] || { echo "distributed_scale.sh: --robots-per-process takes a number" >&2; exit 2; }
      flags+=(--robots-per-process "$2"); shift 2 ;;
    --density) density="$2"; shift 2
      [[ "$density" =~ ^(fixed|constant)$ ]] || { echo "distributed_scale.sh: --density is fixed or constant" >&2; exit 2; } ;;
    -h|--help) sed -n '2,25p' "$0"; exit 0 ;;
    -*) echo "distributed_scale.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
    *) [[ "$1" =~ ^[1-9][0-9]*$ ]] || { echo "distributed_scale.sh: $1 is not a number of agents" >&2; exit 2; }
       sizes+=("$1"); shift ;;
  esac
done
[ ${#sizes[@]} -gt 0 ] || sizes=(50 100 200)
[ -x "$swarm" ] || { echo "build first: scripts/test or ./swarm" >&2; exit 1; }
# The floor's program is a bench target, which ./swarm does not build: built here, before any run is timed.
floor="$build/bin/swarm-fanout-floor"
[ -x "$floor" ] || cmake --build "$build" --target swarm-fanout-floor >/dev/null 2>&1 || true
command -v nstat >/dev/null || { echo "distributed_scale.sh needs nstat (Debian package iproute2)" >&2; exit 1; }
work="$(mktemp -d /tmp/swarm-scale.XXXXXX)"

cpu_busy() { awk '/^cpu /{print $2+$3+$4+$7+$8, $2+$3+$4+$5+$6+$7+$8}' /proc/stat; }
rcvbuf_errors() { nstat -az UdpRcvbufErrors | awk '/UdpRcvbufErrors/{print $2}'; }
udp_in() { nstat -az UdpInDatagrams | awk '/UdpInDatagrams/{print $2}'; }
# Datagrams the host received: over UDP, and through the agents' mailboxes (--mailboxes), which UDP does not count.
datagrams_in() { echo $(( $(udp_in) + $("$swarm" mailboxes | awk '/^total:/{print $4}') )); }
# The newest tick in the monitor's metrics.csv so far (0 before its first row).
metrics_tick() { tail -n 1 "$1/metrics.csv" 2>/dev/null | awk -F, '$1 ~ /^[0-9]+$/ {t=$1} END {print t+0}'; }
steady_from_tick=50
# The steady stretch ends a few ticks before the last: by the time the monitor has written the last tick, agents
# have begun to stop, and an agent's mailbox (and what it counted) goes with it.
steady_until_before_end=5

# The scenario of N agents: the fixed map, or a disc of $cells_per_robot cells per robot.
cells_per_robot=283
scenario_for() {
  if [ "$density" = fixed ]; then
    echo "$root/bench/scale.textproto"
    return
  fi
  local side
  side=$(python3 -c "import math; print(2 * round(math.sqrt($cells_per_robot * $1 / math.pi)) + 4)")
  python3 "$root/scripts/make_maps.py" --disc "$side" "$work/disc-$1.pgm"
  sed "s|^map: .*|map: \"$work/disc-$1.pgm\"|" "$root/bench/scale.textproto" >"$work/scale-$1.textproto"
  echo "$work/scale-$1.textproto"
}

echo "command: bench/distributed_scale.sh --runs $runs --ticks $ticks --density $density ${flags[*]} ${sizes[*]}"
echo "commit: $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)"
for n in "${sizes[@]}"; do
  scenario=$(scenario_for "$n")
  "$swarm" sim "$scenario" --agents "$n" --max-ticks "$ticks" --out "$work/sim-n$n" >"$work/sim-n$n.log" 2>&1 ||
    { echo "swarm sim failed on $scenario (log: $work/sim-n$n.log)" >&2; exit 1; }
  for r in $(seq 1 "$runs"); do
    out="$work/n$n-r$r"
    read -r busy0 total0 < <(cpu_busy)
    drops0=$(rcvbuf_errors)
    set +e
    "$swarm" run "$scenario" --agents "$n" "${flags[@]}" --max-ticks "$ticks" --out "$out" \
      --quiet --max-seconds 900 >"$out.log" 2>&1 &
    run_pid=$!
    # PSS of the agents a few seconds into the run; CPU and datagrams over the steady state.
    pss=""
    steady=(- - - - - -)
    while kill -0 $run_pid 2>/dev/null; do
      sleep 0.1
      tick=$(metrics_tick "$out")
      if [ "${steady[0]}" = - ] && [ "$tick" -ge $steady_from_tick ]; then
        read -r b t < <(cpu_busy)
        steady[0]=$tick; steady[1]=$b; steady[2]=$t; steady[3]=$(datagrams_in)
      elif [ "${steady[0]}" != - ] && [ "${steady[4]}" = - ] && [ "$tick" -ge $((ticks - steady_until_before_end)) ]; then
        read -r b t < <(cpu_busy)
        steady[4]=$tick; steady[5]="$b $t $(datagrams_in)"
      fi
      if [ -z "$pss" ] && grep -qs "tick 0 in" "$out/logs/world.log"; then
        sleep 3
        domain=$(sed -n 's/.*on DDS domain \([0-9]*\).*/\1/p' "$out.log" | head -1)
        pss=$(for p in $(pgrep -f "swarm-agent .*--domain $domain "); do awk '/^Pss:/{print $2}' /proc/$p/smaps_rollup 2>/dev/null; done |
              awk '{s+=$1; k++} END {if (k) printf "%.1f", s/k/1024; else print "-"}')
      fi
    done
    wait $run_pid
    status=$?
    set -e
    read -r busy1 total1 < <(cpu_busy)
    drops1=$(rcvbuf_errors)
    [ "${steady[4]}" != - ] || steady[5]="- - -"
    echo "$n $r $status $busy0 $total0 $busy1 $total1 ${pss:--} $((drops1 - drops0)) $out ${steady[*]} $work/sim-n$n" >>"$work/runs.txt"
    echo "  N=$n run $r: exit $status ($(head -1 "$out.log" | sed 's/.* on DDS domain [0-9]* (\(.*\)), run directory.*/\1/'))" >&2
  done
done
# The floor: one sender to 18 receivers (about the agents a beacon reaches in bench/scale.textproto's
# 3 x 3 cells at 100 agents), every datagram waking its receiver (100 Hz); and 18 a round at 10 Hz (the
# neighbours that beacon in one phase of a tick) taken with one wake-up and a 5 ms wait.
if [ -x "$floor" ]; then
  floor_lines=$("$floor" 100 18 5; "$floor" 10 18 5 18 5)
else
  floor_lines="(no $floor: it could not be built; SWARM_BUILD_BENCH=OFF?)"
fi
python3 - "$work/runs.txt" <<'PY'
import json, statistics, sys

def load(line):
    n, r, status, b0, t0, b1, t1, pss, drops, out, s_tick0, s_b0, s_t0, s_datagrams0, s_tick1, s_b1, s_t1, s_datagrams1, sim = line.split()
    row = {"n": int(n), "status": int(status), "cpu": 100.0 * (float(b1) - float(b0)) / max(1.0, float(t1) - float(t0)),
           "pss": None if pss == "-" else float(pss), "drops": int(drops)}
    try:
        row["sim_coverage"] = 100.0 * json.load(open(sim + "/summary.json"))["coverage_rate"]
    except Exception:
        pass
    try:
        s = json.load(open(out + "/summary.json"))
    except Exception:
        return row
    net = s.get("network", {})
    steady = net.get("steady_state")
    if steady and s_tick1 != "-":
        # /proc/stat counts jiffies of 10 ms; the host's CPU-seconds over the steady stretch.
        cpu_s = (float(s_b1) - float(s_b0)) / 100.0
        beacons = steady["beacons_received_by_agents_per_tick"] * (int(s_tick1) - int(s_tick0))
        if beacons > 0:
            row["us_per_beacon"] = 1e6 * cpu_s / beacons
            if net.get("transport") == "udp":
                row["datagrams_per_beacon"] = (int(s_datagrams1) - int(s_datagrams0)) / beacons
    ticks, alive = s.get("ticks") or 0, s.get("alive") or 0
    row.update(joined=net.get("all_joined_seconds"), delivered=net.get("in_range_delivery"),
               p99=net.get("beacon_age_p99_ms"),
               stretch=1.0 + net.get("loop_overruns", 0) / max(1, ticks * alive), alive=alive,
               processes=net.get("agent_processes"), coverage=100.0 * s.get("coverage_rate", 0.0))
    try:
        row["lost"] = sum(" lost agent=" in event for event in open(out + "/events.log"))
    except OSError:
        pass
    return row

rows = [load(l) for l in open(sys.argv[1]) if l.strip()]
# name, key, format, which end is the worst
cols = [("join_s", "joined", "%.1f", max), ("delivered", "delivered", "%.4f", min), ("age_p99_ms", "p99", "%.1f", max),
        ("tick_stretch", "stretch", "%.3f", max), ("alive", "alive", "%d", min), ("lost", "lost", "%d", max),
        ("cpu_%", "cpu", "%.1f", max), ("pss_MB", "pss", "%.1f", max),
        ("rcvbuf_drops", "drops", "%d", max), ("us_per_beacon", "us_per_beacon", "%.1f", max),
        ("datagrams_per_beacon", "datagrams_per_beacon", "%.2f", max), ("processes", "processes", "%d", min),
        ("coverage_%", "coverage", "%.2f", min), ("sim_coverage_%", "sim_coverage", "%.2f", min)]
print("%5s %8s  " % ("N", "joined") + "  ".join("%21s" % ("%s med/worst" % c[0]) for c in cols))
for n in sorted({r["n"] for r in rows}):
    mine = [r for r in rows if r["n"] == n]
    full = sum(1 for r in mine if r["status"] == 0 and r.get("joined") is not None and r.get("alive") == n)
    cells = []
    for name, key, fmt, worst in cols:
        vals = [r.get(key) for r in mine]
        have = [v for v in vals if v is not None]
        # A run that produced no value (it never joined) is the worst there is.
        med = fmt % statistics.median(have) if have else "-"
        bad = "-" if len(have) < len(vals) else fmt % worst(have)
        cells.append("%21s" % (med + " / " + bad))
    print("%5d %4d of %-2d " % (n, full, len(mine)) + "  ".join(cells))
PY
echo "processes: agent processes that spoke for the robots; coverage_%: the runs'; sim_coverage_%: swarm sim on the same scenario, seed and ticks"
echo "us_per_beacon: host CPU per in-range beacon an agent received, tick $steady_from_tick to $steady_until_before_end before the end; datagrams_per_beacon: datagrams received on the host per such beacon (UDP and mailboxes)"
echo "$floor_lines"
echo "runs kept in $work"
