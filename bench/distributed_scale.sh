#!/usr/bin/env bash
# Scale benchmark of the distributed swarm: N agent processes at 10 Hz on one host.
# For each N it runs `swarm run bench/scale.textproto` (a radius-95 circle, Table 1 parameters, 200 ticks)
# and prints: discovery time (monitor start to every agent heard), steady-state fraction of in-range
# neighbour beacons delivered, beacon age p50/p99 at the monitor, host CPU over the run, PSS per agent
# process, loop overruns, and (udp only, as root) the discovery packets on loopback.
#
#   bench/distributed_scale.sh [--transport shm|udp] [--discovery-server] [--ticks T] N [N ...]
#   e.g. bench/distributed_scale.sh --transport udp --discovery-server 25 50 100 150 200
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
swarm="${SWARM_BUILD_DIR:-$root/build}/bin/swarm"
transport=shm
ds=()
ticks=200
sizes=()
while [ $# -gt 0 ]; do
  case "$1" in
    --transport) transport="$2"; shift 2 ;;
    --discovery-server) ds=(--discovery-server); shift ;;
    --ticks) ticks="$2"; shift 2 ;;
    *) sizes+=("$1"); shift ;;
  esac
done
[ ${#sizes[@]} -gt 0 ] || sizes=(25 50 100 150 200)
[ -x "$swarm" ] || { echo "build first: scripts/test or ./swarm"; exit 1; }
work="$(mktemp -d /tmp/swarm-scale.XXXXXX)"

count_packets=0
if [ "$transport" = udp ] && [ "$(id -u)" -eq 0 ] && command -v iptables >/dev/null; then count_packets=1; fi
cleanup_rules() { { iptables -w -S INPUT 2>/dev/null | grep -- "swarm-scale" || true; } | sed "s/^-A/-D/" | while read -r r; do eval iptables -w "$r" 2>/dev/null; done; }
[ $count_packets -eq 1 ] && trap cleanup_rules EXIT

cpu_busy() { awk '/^cpu /{print $2+$3+$4+$7+$8, $2+$3+$4+$5+$6+$7+$8}' /proc/stat; }

echo "command: bench/distributed_scale.sh --transport $transport ${ds[*]} --ticks $ticks ${sizes[*]}"
printf "%5s %10s %10s %9s %9s %8s %9s %9s %12s %12s\n" N discovery_s delivered age_p50 age_p99 cpu_% pss_MB overruns disc_packets data_packets
domain=150
for n in "${sizes[@]}"; do
  domain=$((domain + 3))
  out="$work/n$n"
  lo=$((7400 + 250 * domain)); hi=$((7400 + 250 * (domain + (n + 2 + 119) / 120) - 1))
  if [ $count_packets -eq 1 ]; then
    cleanup_rules
    # RTPS user-data ports are odd (7411 + 2 id), metatraffic ports even; everything else on loopback
    # UDP during the run is the discovery server's.
    iptables -w -I INPUT 1 -i lo -p udp -m comment --comment swarm-scale-all 2>/dev/null
    iptables -w -I INPUT 1 -i lo -p udp --dport "$lo:$hi" -m u32 --u32 "0>>22&0x3C@0&0x1=1" -m comment --comment swarm-scale-data 2>/dev/null
  fi
  read -r busy0 total0 < <(cpu_busy)
  "$swarm" run "$root/bench/scale.textproto" --agents "$n" --domain "$domain" --transport "$transport" "${ds[@]}" \
    --max-ticks "$ticks" --out "$out" --quiet --max-seconds 600 >"$work/n$n.log" 2>&1 &
  run_pid=$!
  # PSS of the agents once the run is under way.
  pss=""
  for _ in $(seq 1 600); do
    sleep 0.5
    kill -0 $run_pid 2>/dev/null || break
    if grep -qs "tick 0 in" "$out/logs/world.log" && [ -z "$pss" ]; then
      sleep 3
      pss=$(for p in $(pgrep -f "swarm-agent .*--domain $domain "); do awk '/^Pss:/{print $2}' /proc/$p/smaps_rollup 2>/dev/null; done |
            awk '{s+=$1; k++} END {if (k) printf "%.1f", s/k/1024; else print "-"}')
    fi
  done
  wait $run_pid || echo "N=$n: swarm run exited with $? (see $work/n$n.log)"
  read -r busy1 total1 < <(cpu_busy)
  disc="-"; data="-"
  if [ $count_packets -eq 1 ]; then
    all=$(iptables -w -L INPUT -v -x -n 2>/dev/null | awk '/swarm-scale-all/{print $1}')
    data=$(iptables -w -L INPUT -v -x -n 2>/dev/null | awk '/swarm-scale-data/{print $1}')
    disc=$((all - data))
  fi
  python3 - "$out/summary.json" "$n" "$busy0" "$total0" "$busy1" "$total1" "${pss:--}" "$disc" "$data" <<'PY'
import json, sys
path, n, b0, t0, b1, t1, pss, disc, data = sys.argv[1:]
try:
    s = json.load(open(path))
except Exception:
    print("%5s  (no summary: run failed)" % n); sys.exit(0)
net = s.get("network", {})
cpu = 100.0 * (float(b1) - float(b0)) / max(1.0, float(t1) - float(t0))
fmt = lambda v, f: "-" if v is None else f % v
print("%5s %10s %10s %9s %9s %8.1f %9s %9s %12s %12s" % (
    n, fmt(net.get("all_joined_seconds"), "%.1f"), fmt(net.get("in_range_delivery"), "%.4f"),
    fmt(net.get("beacon_age_p50_ms"), "%.1f"), fmt(net.get("beacon_age_p99_ms"), "%.1f"), cpu, pss,
    net.get("loop_overruns", "-"), disc, data))
PY
done
echo "runs kept in $work"
