# Shell functions for driving a container swarm from a script, whatever runs it: sourced by
# docker/compose_session.sh (docker/compose.yml) and docker/stack_session.sh (docker/stack.yml), which
# define how to reach the run's processes: world_logs (the world's output) and monitor_container (the
# monitor's container id, or nothing yet). Sourced, not run. The caller sets: root (the repository),
# scratch (a folder).

image="swarm-dvf:${SWARM_IMAGE_TAG:-latest}"

free_port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'; }
now() { date +%s.%N; }
seconds_since() { python3 -c "import sys; print(f'{float(sys.argv[2]) - float(sys.argv[1]):.1f}')" "$1" "$(now)"; }

# between LO VALUE HI: true when VALUE is a number in [LO, HI] ("null" is not).
between() {
  python3 -c "import sys
try:
    lo, value, hi = map(float, sys.argv[1:])
except ValueError:
    sys.exit(1)
sys.exit(0 if lo <= value <= hi else 1)" "$1" "$2" "$3"
}

# The base image (built offline when missing) and the swarm-dvf image; the build log is $scratch/build.log.
build_images() {
  if ! docker image inspect debian:bookworm-slim >/dev/null 2>&1; then
    "$root/docker/base-image.sh" || return 1
  fi
  docker build -f "$root/docker/Dockerfile" -t "$image" "$root" >"$scratch/build.log" 2>&1 ||
    { tail -40 "$scratch/build.log"; return 1; }
}

# Waits up to $1 s for the world's "tick 0 in S s" line; prints S.
wait_for_start() {
  local until=$(($(date +%s) + $1)) line
  while [ "$(date +%s)" -lt "$until" ]; do
    line="$(world_logs 2>/dev/null | grep -o 'tick 0 in [0-9.]* s' | sed -n 1p || true)"
    if [ -n "$line" ]; then
      echo "$line" | awk '{print $4}'
      return 0
    fi
    sleep 0.5
  done
  echo "the world never started the run within $1 s" >&2
  return 1
}

# Waits up to $1 s for the monitor container to be there and end the run, then copies its run directory to
# $scratch/$2 and sets run to the folder holding summary.json.
wait_for_record() {
  local monitor="" until=$(($(date +%s) + $1))
  while [ -z "$monitor" ] || [ "$(docker inspect -f '{{.State.Status}}' "$monitor")" != exited ]; do
    monitor="$(monitor_container)"
    if [ "$(date +%s)" -ge "$until" ]; then
      echo "the monitor did not end the run within $1 s" >&2
      return 1
    fi
    sleep 1
  done
  if [ "$(docker inspect -f '{{.State.ExitCode}}' "$monitor")" != 0 ]; then
    echo "the monitor ended with an error" >&2
    return 1
  fi
  mkdir -p "$scratch/$2"
  docker cp "$monitor:/runs/." "$scratch/$2/" >/dev/null
  run="$(dirname "$(find "$scratch/$2" -name summary.json | sed -n 1p)")"
  [ -f "$run/summary.json" ] || { echo "no summary.json in the monitor's run volume" >&2; return 1; }
}

# summary.json's value for KEY, at the top level or in a block such as "network", as text ("null" if none).
summary() {
  python3 - "$run/summary.json" "$1" <<'PY'
import json, sys
def find(node, key):
    if isinstance(node, dict):
        if key in node:
            return node[key]
        for value in node.values():
            found = find(value, key)
            if found is not None:
                return found
    return None
value = find(json.load(open(sys.argv[1])), sys.argv[2])
print("null" if value is None else value)
PY
}

# Warns when the kernel's ARP table, one for all network namespaces and capped by
# net.ipv4.neigh.default.gc_thresh3 (1024 by default), is too small for $1 containers that all talk to each
# other (about N x (N + 4) entries, the estimate `swarm run --netns` uses): past the cap a container can send
# nothing ("neighbor table overflow" in dmesg). Containers cannot raise it; the host's root can.
neighbour_entries_needed() {
  local hosts=$(($1 + 2))
  echo $((hosts * (hosts + 4) + $(wc -l </proc/net/arp) + 256))
}
neighbour_table_check() {
  local cap needed
  cap="$(cat /proc/sys/net/ipv4/neigh/default/gc_thresh3 2>/dev/null || echo 0)"
  needed="$(neighbour_entries_needed "$1")"
  if [ "$cap" -lt "$needed" ]; then
    echo "warning: net.ipv4.neigh.default.gc_thresh3 is $cap, too small for $1 agent containers;" \
      "run: sudo sysctl -w net.ipv4.neigh.default.gc_thresh3=$needed net.ipv4.neigh.default.gc_thresh2=$((needed / 2))"
    return 1
  fi
}
# neighbour_table_fit N: as root, raises that cap for N containers when it is too small (a three-node
# cluster of 30 agents overflowed it here: agents that never heard some of their neighbours, "neighbor table
# overflow" in dmesg), saying so, and sets the array neighbour_table_restore to the command that puts the
# old values back (empty: nothing to put back), for the caller to run at its end.
neighbour_table_fit() {
  neighbour_table_restore=()
  neighbour_table_check "$1" >/dev/null && return 0
  local needed old2 old3
  needed="$(neighbour_entries_needed "$1")"
  old2="$(cat /proc/sys/net/ipv4/neigh/default/gc_thresh2)"
  old3="$(cat /proc/sys/net/ipv4/neigh/default/gc_thresh3)"
  sysctl -qw net.ipv4.neigh.default.gc_thresh3="$needed" net.ipv4.neigh.default.gc_thresh2="$((needed / 2))" || return 1
  neighbour_table_restore=(sysctl -qw net.ipv4.neigh.default.gc_thresh3="$old3" net.ipv4.neigh.default.gc_thresh2="$old2")
  echo "raised net.ipv4.neigh.default.gc_thresh3 from $old3 to $needed for $1 containers (put back at the end)"
}

# Kills $1 agent containers half a second after the world's delay to tick 0 ($2 s, from wait_for_start) has
# passed: everything slow is done before, since the run ends when the agents converge and a kill after that
# is no kill at all. Sets victims (their robot ids) and survivor (an agent container left running).
kill_agents_after_start() {
  local count="$1" delay="$2" container id
  local -a containers
  mapfile -t containers < <(agent_containers)
  victims=()
  for container in "${containers[@]:0:$count}"; do
    id="$(docker logs "$container" 2>&1 | sed -n 's/.*agent \([0-9]*\): joined run.*/\1/p' | sed -n 1p)"
    [ -n "$id" ] || { echo "agent container $container never said which id it has" >&2; return 1; }
    victims+=("$id")
  done
  sleep "$(python3 -c "print($delay + 0.5)")"
  docker kill "${containers[@]:0:$count}" >/dev/null
  survivor="${containers[$count]}"
}
