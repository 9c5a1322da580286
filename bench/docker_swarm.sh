#!/usr/bin/env bash
# Benchmark of the container swarm on the circle scenario: docker/compose.yml (default) or docker/stack.yml
# (--stack, on this engine's swarm, or a single-node swarm it starts and leaves). For each N and each of
# --runs K runs it starts the swarm, then prints how long the start command took, the time from it to tick 0,
# the time from tick 0 to the monitor's record, the convergence tick and coverage, agents alive, the loss
# the agents measured, host CPU over the run and the mean memory of one agent container; then the median
# and the worst of the K runs; then it removes the swarm. The image is built first if needed.
#
# --exact (Compose) sets SWARM_AGENTS=N as well, so that the world waits for exactly N; a stack always does.
#
#   bench/docker_swarm.sh [--stack] [--runs K] [--exact] [--kernel-loss 20%] [--kernel-delay 100ms] N [N ...]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
sizes=()
exact=0
stack_mode=0
runs=1
unset SWARM_AGENTS SWARM_KERNEL_LOSS SWARM_KERNEL_DELAY SWARM_KERNEL_JITTER SWARM_LOSS SWARM_LATENCY SWARM_JITTER
while [ $# -gt 0 ]; do
  case "$1" in
    --stack) stack_mode=1; shift ;;
    --runs) runs="$2"; shift 2 ;;
    --exact) exact=1; shift ;;
    --kernel-loss) export SWARM_KERNEL_LOSS="$2"; shift 2 ;;
    --kernel-delay) export SWARM_KERNEL_DELAY="$2"; shift 2 ;;
    -*) echo "unknown option $1" >&2; exit 2 ;;
    *) sizes+=("$1"); shift ;;
  esac
done
case "$runs" in '' | *[!0-9]* | 0) echo "--runs $runs: give a whole number >= 1" >&2; exit 2 ;; esac
[ ${#sizes[@]} -gt 0 ] || sizes=(10 20 30)
scratch="$(mktemp -d /tmp/swarm-docker-bench-XXXXXX)"
if [ $stack_mode -eq 1 ]; then
  stack="swarm-dvf-bench-$$"
  # shellcheck source=../docker/stack_session.sh
  source "$root/docker/stack_session.sh"
  stack_find || { echo "$stack_problem"; exit 1; }
  trap 'swarm_down || true; stack_leave || true; rm -rf "$scratch"' EXIT
  export SWARM_NET="${SWARM_BENCH_NET:-10.80}"
  tool="docker stack deploy (swarm mode$([ "$swarm_started" -eq 0 ] || echo ", single node started here"))"
else
  project="swarm-dvf-bench-$$"
  # shellcheck source=../docker/compose_session.sh
  source "$root/docker/compose_session.sh"
  compose_find || { echo "$compose_problem"; exit 1; }
  trap 'swarm_down; rm -rf "$scratch"' EXIT
  export SWARM_NET="${SWARM_BENCH_NET:-172.30}"
  tool="${compose[*]}"
fi
export SWARM_SCENARIO=circle SWARM_MAX_SECONDS=900
SWARM_WEB_PORT="$(free_port)"
export SWARM_WEB_PORT

cpu_busy() { awk '/^cpu /{print $2+$3+$4+$7+$8, $2+$3+$4+$5+$6+$7+$8}' /proc/stat; }
# Mean memory of one agent container, now.
agent_memory() {
  docker stats --no-stream --format '{{.MemUsage}}' $(agent_containers) |
    awk '{ v = $1; f = 1; if (v ~ /GiB/) f = 1024; if (v ~ /KiB/) f = 1 / 1024; sub(/[A-Za-z]+$/, "", v); s += v * f; k++ }
         END { if (k) printf "%.1f", s / k }'
}

started="$(now)"
build_images || { echo "the images did not build"; exit 1; }
echo "command: bench/docker_swarm.sh$([ $stack_mode -eq 0 ] || echo " --stack") --runs $runs$([ $exact -eq 0 ] || echo " --exact")${SWARM_KERNEL_LOSS:+ --kernel-loss $SWARM_KERNEL_LOSS}${SWARM_KERNEL_DELAY:+ --kernel-delay $SWARM_KERNEL_DELAY} ${sizes[*]}"
echo "commit: $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown); $tool; images ready in $(seconds_since "$started") s; $(nproc) cores"
header() { printf "%4s %4s %8s %11s %13s %6s %10s %7s %8s %7s %11s\n" N run start_s to_tick0_s to_record_s ticks coverage_% alive loss_% cpu_% agent_MiB; }
header
rows="$scratch/rows"
for n in "${sizes[@]}"; do
  neighbour_table_check "$n" || true
  [ $exact -eq 0 ] || export SWARM_AGENTS="$n"
  : >"$rows"
  for ((k = 1; k <= runs; k++)); do
    read -r busy0 total0 < <(cpu_busy)
    started="$(now)"
    swarm_up "$n" >"$scratch/up.log" 2>&1 || { cat "$scratch/up.log"; exit 1; }
    up_seconds="$(seconds_since "$started")"
    wait_for_start 300 >/dev/null || exit 1
    to_tick0="$(seconds_since "$started")"
    ticking="$(now)"
    sleep 3
    memory="$(agent_memory)"
    wait_for_record 600 "n$n-$k" || exit 1
    to_record="$(seconds_since "$ticking")"
    read -r busy1 total1 < <(cpu_busy)
    cpu="$(awk -v b=$((busy1 - busy0)) -v t=$((total1 - total0)) 'BEGIN { printf "%.0f", 100 * b / t }')"
    printf "%4s %4s %8s %11s %13s %6s %10.2f %7s %8.2f %7s %11s\n" "$n" "$k" "$up_seconds" "$to_tick0" "$to_record" \
      "$(summary convergence_tick)" "$(python3 -c "print(100 * $(summary coverage_rate))")" "$(summary alive)" \
      "$(python3 -c "print(100 * $(summary agent_loss_rate))")" "$cpu" "$memory" | tee -a "$rows"
    swarm_down
  done
  # Median and worst (the largest time, the fewest alive) of the runs of this N.
  python3 - "$rows" <<'PY'
import statistics, sys
rows = [line.split() for line in open(sys.argv[1]) if line.strip()]
cols = list(zip(*rows))
def col(i): return [float(v) for v in cols[i]]
for label, pick in (("med", statistics.median), ("worst", None)):
    out = [cols[0][0], label]
    for i in range(2, len(cols)):
        values = col(i)
        if pick:
            out.append("%g" % pick(values))
        else:
            out.append("%g" % (min(values) if i in (6, 7) else max(values)))
    print("%4s %4s %8s %11s %13s %6s %10s %7s %8s %7s %11s" % tuple(out))
PY
done
