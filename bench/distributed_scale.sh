#!/usr/bin/env bash
# Scale benchmark of the distributed swarm: N agent processes at 10 Hz on one host, R runs per N.
# Each run is `swarm run bench/scale.textproto --agents N` (a radius-95 circle, Table 1 parameters, 200
# ticks) with swarm run's own choice of transport and discovery unless --transport/--discovery-server
# are given. Per N it prints how many runs joined every agent (all heard, and all alive at the end), then the
# median and the worst run of: join time (monitor start to every agent heard), steady-state in-range
# delivery, beacon age p99 at the monitor, tick stretch (1 + skipped ticks per agent tick: the agents keep
# the wall clock, so a host that cannot keep up skips ticks instead of running longer), agents alive at
# the end, `lost` events (a robot silent past its deadline, back or not), host CPU, PSS per agent process,
# and the UDP datagrams the host dropped on full receive buffers (nstat UdpRcvbufErrors).
#
#   bench/distributed_scale.sh [--runs R] [--ticks T] [--transport shm|udp] [--discovery-server] [--secure] N ...
#   e.g. bench/distributed_scale.sh --runs 5 100 200 300
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
swarm="${SWARM_BUILD_DIR:-$root/build}/bin/swarm"
runs=3
ticks=200
flags=()
sizes=()
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs="$2"; shift 2 ;;
    --ticks) ticks="$2"; shift 2 ;;
    --transport) flags+=(--transport "$2"); shift 2 ;;
    --discovery-server) flags+=(--discovery-server); shift ;;
    --secure) flags+=(--secure); shift ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    -*) echo "distributed_scale.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
    *) [[ "$1" =~ ^[1-9][0-9]*$ ]] || { echo "distributed_scale.sh: $1 is not a number of agents" >&2; exit 2; }
       sizes+=("$1"); shift ;;
  esac
done
[ ${#sizes[@]} -gt 0 ] || sizes=(50 100 200)
[ -x "$swarm" ] || { echo "build first: scripts/test or ./swarm" >&2; exit 1; }
command -v nstat >/dev/null || { echo "distributed_scale.sh needs nstat (Debian package iproute2)" >&2; exit 1; }
work="$(mktemp -d /tmp/swarm-scale.XXXXXX)"

cpu_busy() { awk '/^cpu /{print $2+$3+$4+$7+$8, $2+$3+$4+$5+$6+$7+$8}' /proc/stat; }
rcvbuf_errors() { nstat -az UdpRcvbufErrors | awk '/UdpRcvbufErrors/{print $2}'; }

echo "command: bench/distributed_scale.sh --runs $runs --ticks $ticks ${flags[*]} ${sizes[*]}"
echo "commit: $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)"
for n in "${sizes[@]}"; do
  for r in $(seq 1 "$runs"); do
    out="$work/n$n-r$r"
    read -r busy0 total0 < <(cpu_busy)
    drops0=$(rcvbuf_errors)
    set +e
    "$swarm" run "$root/bench/scale.textproto" --agents "$n" "${flags[@]}" --max-ticks "$ticks" --out "$out" \
      --quiet --max-seconds 900 >"$out.log" 2>&1 &
    run_pid=$!
    # PSS of the agents a few seconds into the run.
    pss=""
    while kill -0 $run_pid 2>/dev/null; do
      sleep 0.5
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
    echo "$n $r $status $busy0 $total0 $busy1 $total1 ${pss:--} $((drops1 - drops0)) $out" >>"$work/runs.txt"
    echo "  N=$n run $r: exit $status ($(head -1 "$out.log" | sed 's/.* on DDS domain [0-9]* (\(.*\)), run directory.*/\1/'))" >&2
  done
done
python3 - "$work/runs.txt" <<'PY'
import json, statistics, sys

def load(line):
    n, r, status, b0, t0, b1, t1, pss, drops, out = line.split()
    row = {"n": int(n), "status": int(status), "cpu": 100.0 * (float(b1) - float(b0)) / max(1.0, float(t1) - float(t0)),
           "pss": None if pss == "-" else float(pss), "drops": int(drops)}
    try:
        s = json.load(open(out + "/summary.json"))
    except Exception:
        return row
    net = s.get("network", {})
    ticks, alive = s.get("ticks") or 0, s.get("alive") or 0
    row.update(joined=net.get("all_joined_seconds"), delivered=net.get("in_range_delivery"),
               p99=net.get("beacon_age_p99_ms"),
               stretch=1.0 + net.get("loop_overruns", 0) / max(1, ticks * alive), alive=alive)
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
        ("rcvbuf_drops", "drops", "%d", max)]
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
echo "runs kept in $work"
