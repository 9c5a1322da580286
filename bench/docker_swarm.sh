#!/usr/bin/env bash
# Benchmark of the container swarm (docker/compose.yml): for each N, `up -d --scale agent=N` on the
# circle scenario (the world counts who joins), then prints how long Compose took to create the
# containers, the time from `up` to tick 0, the time from tick 0 to the monitor's record, the
# convergence tick and coverage, the loss the agents measured, host CPU over the run and the mean memory
# of one agent container; then `down -v`. The image is built first if needed.
#
# --exact sets SWARM_AGENTS=N as well, so that the world waits for exactly N.
#
#   bench/docker_swarm.sh [--exact] [--kernel-loss 20%] [--kernel-delay 100ms] N [N ...]     e.g. 10 20 30 40
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck source=../docker/compose_session.sh
source "$root/docker/compose_session.sh"
sizes=()
exact=0
unset SWARM_AGENTS SWARM_KERNEL_LOSS SWARM_KERNEL_DELAY SWARM_KERNEL_JITTER SWARM_LOSS SWARM_LATENCY SWARM_JITTER
while [ $# -gt 0 ]; do
  case "$1" in
    --exact) exact=1; shift ;;
    --kernel-loss) export SWARM_KERNEL_LOSS="$2"; shift 2 ;;
    --kernel-delay) export SWARM_KERNEL_DELAY="$2"; shift 2 ;;
    *) sizes+=("$1"); shift ;;
  esac
done
[ ${#sizes[@]} -gt 0 ] || sizes=(10 20 30)
compose_find || { echo "$compose_problem"; exit 1; }
project="swarm-dvf-bench-$$"
scratch="$(mktemp -d /tmp/swarm-docker-bench-XXXXXX)"
trap 'swarm_down; rm -rf "$scratch"' EXIT
export SWARM_NET="${SWARM_BENCH_NET:-172.30}" SWARM_SCENARIO=circle SWARM_MAX_SECONDS=900
SWARM_WEB_PORT="$(free_port)"
export SWARM_WEB_PORT

cpu_busy() { awk '/^cpu /{print $2+$3+$4+$7+$8, $2+$3+$4+$5+$6+$7+$8}' /proc/stat; }

started="$(now)"
build_images || { echo "the images did not build"; exit 1; }
echo "command: bench/docker_swarm.sh$([ $exact -eq 0 ] || echo " --exact")${SWARM_KERNEL_LOSS:+ --kernel-loss $SWARM_KERNEL_LOSS}${SWARM_KERNEL_DELAY:+ --kernel-delay $SWARM_KERNEL_DELAY} ${sizes[*]}"
echo "compose: ${compose[*]}; images ready in $(seconds_since "$started") s; $(nproc) cores"
printf "%4s %8s %11s %13s %6s %10s %7s %8s %7s %11s\n" \
  N up_d_s to_tick0_s to_record_s ticks coverage_% alive loss_% cpu_% agent_MiB
for n in "${sizes[@]}"; do
  neighbour_table_check "$n" || true
  [ $exact -eq 0 ] || export SWARM_AGENTS="$n"
  read -r busy0 total0 < <(cpu_busy)
  started="$(now)"
  dc up -d --scale agent="$n" >"$scratch/up-$n.log" 2>&1 || { cat "$scratch/up-$n.log"; exit 1; }
  up_seconds="$(seconds_since "$started")"
  wait_for_start 300 >/dev/null || exit 1
  to_tick0="$(seconds_since "$started")"
  ticking="$(now)"
  sleep 3
  # Mean memory of one agent container while the swarm runs.
  memory="$(docker stats --no-stream --format '{{.MemUsage}}' $(dc ps -q agent) |
    awk '{ v = $1; f = 1; if (v ~ /GiB/) f = 1024; if (v ~ /KiB/) f = 1 / 1024; sub(/[A-Za-z]+$/, "", v); s += v * f; k++ }
         END { if (k) printf "%.1f", s / k }')"
  wait_for_record 600 "n$n" || exit 1
  to_record="$(seconds_since "$ticking")"
  read -r busy1 total1 < <(cpu_busy)
  cpu="$(awk -v b=$((busy1 - busy0)) -v t=$((total1 - total0)) 'BEGIN { printf "%.0f", 100 * b / t }')"
  printf "%4s %8s %11s %13s %6s %10.2f %7s %8.2f %7s %11s\n" "$n" "$up_seconds" "$to_tick0" "$to_record" \
    "$(summary convergence_tick)" "$(python3 -c "print(100 * $(summary coverage_rate))")" "$(summary alive)" \
    "$(python3 -c "print(100 * $(summary agent_loss_rate))")" "$cpu" "$memory"
  swarm_down
done
