#!/usr/bin/env bash
# The container swarm of docker/compose.yml end to end, on this machine's Docker engine:
#   1. build the base image (offline, when it is missing) and the swarm-dvf image;
#   2. start a world, a monitor and 20 agent containers with `--scale agent=20` alone (the world counts
#      who joins); the swarm converges (monitor's summary.json) and the dashboard answers on its port;
#      then 3 containers of 4 robots each (SWARM_ROBOTS_PER_AGENT=4): 12 robots in 3 processes converge;
#   3. again, sized by SWARM_AGENTS=20, with 20 % kernel loss and 100 ms kernel delay inside every agent container; 3 agent
#      containers are killed at about tick 20: the monitor reports each of them, the other 17
#      converge, and the loss the agents measured is the 20 % the kernel applied;
#   4. secured: keys from `swarm keys`, SWARM_KEYS, 6 agents: every container holds its own kind's keys
#      only, and the swarm converges with the record saying dds-security;
#   5. tear down: no container, network or volume of the test's project is left.
# Exits 77 (ctest: skipped) with the reason when no Docker engine or Compose is there.
# Usage: [SWARM_COMPOSE="docker-compose"] tests/docker/compose_swarm_test.sh [REPOSITORY_ROOT [SWARM_BINARY]]
set -euo pipefail
# Pipes here end in `sed -n`, never `head`: head's early exit kills the writer with SIGPIPE, and pipefail
# then ends the test at that line without a word (seen once, at `dc ps -q agent | head -n1`, in two runs).

root="$(cd "${1:-$(dirname "${BASH_SOURCE[0]}")/../..}" && pwd)"
swarm="${2:-$root/build/bin/swarm}"
skip() {
  echo "SKIPPED: $*"
  exit 77
}
command -v python3 >/dev/null || skip "python3 is needed to read summary.json"
# shellcheck source=../../docker/compose_session.sh
source "$root/docker/compose_session.sh"
compose_find || skip "$compose_problem"

project="swarm-dvf-test-$$"
scratch="$(mktemp -d /tmp/swarm-docker-test-XXXXXX)"
# A subnet and a port of the test's own, so that a swarm the user has up is not disturbed.
export SWARM_NET="${SWARM_TEST_NET:-172.29}"
SWARM_WEB_PORT="$(free_port)"
export SWARM_WEB_PORT SWARM_SCENARIO=circle SWARM_MAX_SECONDS=600
unset SWARM_AGENTS SWARM_KERNEL_LOSS SWARM_KERNEL_DELAY SWARM_KERNEL_JITTER SWARM_LOSS SWARM_LATENCY SWARM_JITTER \
  SWARM_KEYS SWARM_DOMAIN
agents=20

# shellcheck source=checks.sh
source "$root/tests/docker/checks.sh"
fatal() {
  echo "FAILED: $*"
  dc logs --no-color --tail 40 world monitor 2>&1 | tail -80 || true
  exit 1
}
cleanup() {
  swarm_down
  rm -rf "$scratch"
}
trap cleanup EXIT

echo "== docker swarm test: project $project, ${compose[*]}, network $SWARM_NET.0.0/16, dashboard port $SWARM_WEB_PORT"
started="$(now)"
build_images || fatal "the images did not build (docker/base-image.sh, docker/Dockerfile)"
build_seconds="$(seconds_since "$started")"

# A bad setting stops a container at once, with status 2 and the variable named.
status=0
out="$(docker run --rm -e SWARM_SCENARIO=nope "$image" world 2>&1)" || status=$?
check "SWARM_SCENARIO=nope stops the world with status 2 ($status)" test "$status" -eq 2
check "... saying what is wrong and what is allowed" \
  has "$out" "SWARM_SCENARIO=nope: no such file, and no built-in scenario of that name (built-ins: circle"
status=0
out="$(docker run --rm --cap-add NET_ADMIN -e SWARM_KERNEL_LOSS=20x -e SWARM_AGENT_SUBNET=172.17.0.0/16 "$image" agent 2>&1)" || status=$?
check "SWARM_KERNEL_LOSS=20x stops the agent with status 2 ($status)" test "$status" -eq 2
check "... saying what is wrong" has "$out" "20x: not a probability"
status=0
out="$(docker run --rm -e SWARM_ROBOTS_PER_AGENT=0 "$image" agent 2>&1)" || status=$?
check "SWARM_ROBOTS_PER_AGENT=0 stops the agent with status 2 ($status)" test "$status" -eq 2
check "... saying what is allowed" has "$out" "an agent container hosts 1 to 1000 robots"

# --- 2. a clean swarm, sized by --scale alone ---------------------------------------------------
started="$(now)"
dc up -d --scale agent=$agents >"$scratch/up.log" 2>&1 || { cat "$scratch/up.log"; fatal "up failed"; }
up_seconds="$(seconds_since "$started")"
delay="$(wait_for_start 120)" || fatal "the clean swarm did not start"
startup_seconds="$(seconds_since "$started")"
ticking="$(now)"
check "the agent containers are running" test "$(dc ps -q agent | wc -l)" -eq $agents
check "the world counted the $agents agents that joined" sh -c "docker logs $(dc ps -q world) 2>&1 | grep -q '$agents of $agents agents joined'"
sleep "$delay"
state="$(python3 -c "import urllib.request; print(urllib.request.urlopen('http://127.0.0.1:$SWARM_WEB_PORT/api/state', timeout=5).read().decode())" 2>&1 || true)"
check "the dashboard on 127.0.0.1:$SWARM_WEB_PORT shows the 20 robots" \
  python3 -c "import json,sys; sys.exit(0 if len(json.loads(sys.argv[1])['robots']) == 20 else 1)" "$state"
wait_for_record 300 clean || fatal "no record of the clean swarm"
convergence_seconds="$(seconds_since "$ticking")"
check "the clean swarm converged (convergence_tick $(summary convergence_tick))" test "$(summary convergence_tick)" != null
check "all 20 agents alive at the end ($(summary alive))" test "$(summary alive)" = 20
check "no loss without impairment (measured $(summary agent_loss_rate))" between 0 "$(summary agent_loss_rate)" 0.02
check "every agent joined" grep -q "all_joined agents=20" "$run/events.log"
clean_age="$(summary agent_beacon_age_mean_ms)"
clean_ticks="$(summary convergence_tick)"
swarm_down

# --- 2b. robots sharing agent containers: 3 containers of 4 robots -------------------------------
SWARM_ROBOTS_PER_AGENT=4 dc up -d --scale agent=3 >"$scratch/up.log" 2>&1 || { cat "$scratch/up.log"; fatal "up failed"; }
wait_for_start 120 >/dev/null || fatal "the swarm of shared containers did not start"
check "the world counted the 12 robots of the 3 containers" sh -c "docker logs $(dc ps -q world) 2>&1 | grep -q '12 of 12 agents joined'"
wait_for_record 300 shared || fatal "no record of the swarm of shared containers"
check "12 robots in 3 agent processes ($(summary agents), $(summary agent_processes))" \
  test "$(summary agents) $(summary agent_processes)" = "12 3"
check "the 12 robots converged (convergence_tick $(summary convergence_tick))" test "$(summary convergence_tick)" != null
check "all 12 alive at the end ($(summary alive))" test "$(summary alive)" = 12
swarm_down

# --- 3. kernel loss and delay inside the agents, and 3 agents killed ---------------------------
export SWARM_AGENTS=$agents SWARM_KERNEL_LOSS=20% SWARM_KERNEL_DELAY=100ms
dc up -d >"$scratch/up.log" 2>&1 || { cat "$scratch/up.log"; fatal "up failed"; }
delay="$(wait_for_start 120)" || fatal "the impaired swarm did not start"
# Right after tick 0: the run ends when the agents converge (77 ticks, 7.7 s, at the fastest seen).
kill_agents_after_start 3 "$delay" || fatal "could not kill agents of the impaired swarm"
check "the agent's kernel drops 20 % of UDP from the other agents" \
  sh -c "docker exec $survivor iptables -S SWARM-IMPAIR | grep -q -- '-s $SWARM_NET.128.0/17 -p udp -m statistic --mode random --probability 0.2'"
check "the agent's kernel queues UDP from the other agents for swarm-netdelay" \
  sh -c "docker exec $survivor iptables -S SWARM-IMPAIR | grep -q -- '-j NFQUEUE --queue-num 0'"
echo "killed the agent containers of agents ${victims[*]}"
wait_for_record 300 impaired || fatal "no record of the impaired swarm"
check_victims_lost
check "the other 17 converged (convergence_tick $(summary convergence_tick))" test "$(summary convergence_tick)" != null
check "17 agents alive at the end ($(summary alive))" test "$(summary alive)" = 17
loss="$(summary agent_loss_rate)"
check "the agents measured the kernel's 20 % loss ($loss)" between 0.17 "$loss" 0.23
age="$(summary agent_beacon_age_mean_ms)"
added="$(python3 -c "import sys; print(f'{float(sys.argv[2]) - float(sys.argv[1]):.1f}')" "$clean_age" "$age" 2>/dev/null || echo null)"
# Each process ticks at a phase of its own (agent::tickPhaseNs), and a robot uses its neighbours' beacons of the
# tick before. Held 100 ms (one tick), a beacon still makes its receiver's tick when the receiver's phase is
# later than its sender's, and misses it by one tick otherwise: about half of the pairs, so about 50 ms older
# (+58 ms measured), as under `swarm run --netns`. Without the delay the two runs agree within a few ms.
check "beacons are older by about half the kernel's 100 ms ($clean_age ms -> $age ms: +$added ms)" between 30 "$added" 160
check "the run record names the kernel impairment" grep -q '"kernel_configured": {"loss": 0.2, "delay_ms": 100,' "$run/summary.json"
# Stopped, each agent's swarm-netdelay says what it held.
dc stop --timeout 10 >/dev/null 2>&1
held="$(docker logs "$survivor" 2>&1 | grep -o 'delayed [0-9]* packets, mean [0-9.]* ms' || true)"
check "an agent's swarm-netdelay held its packets 100 ms ($held)" \
  sh -c "echo '$held' | awk '{ exit !(\$2 > 1000 && \$5 > 99 && \$5 < 101) }'"

# --- 4. DDS Security: keys from swarm keys, given with SWARM_KEYS ------------------------------
swarm_down
unset SWARM_KERNEL_LOSS SWARM_KERNEL_DELAY
"$swarm" keys "$scratch/keys" --domain 0 >"$scratch/keys.log" 2>&1 || fatal "swarm keys failed: $(cat "$scratch/keys.log")"
export SWARM_KEYS="$scratch/keys" SWARM_AGENTS=6
dc up -d >"$scratch/up.log" 2>&1 || { cat "$scratch/up.log"; fatal "up failed"; }
wait_for_start 180 >/dev/null || fatal "the secured swarm did not start"
agent="$(dc ps -q agent | sed -n 1p)"
agent_keys="$(docker exec "$agent" ls /keys 2>&1 | tr '\n' ' ')"
check "an agent container holds the agents' keys and neither the CA's key nor the world's ($agent_keys)" \
  sh -c "echo '$agent_keys' | grep -q 'agent.pem' && ! echo '$agent_keys' | grep -qE 'ca.key|world'"
check "the world authenticated as world" sh -c "docker logs $(dc ps -q world) 2>&1 | grep -q -- '--security-identity world'"
wait_for_record 300 secured || fatal "no record of the secured swarm"
check "the secured swarm converged (convergence_tick $(summary convergence_tick))" test "$(summary convergence_tick)" != null
check "6 agents alive at the end ($(summary alive))" test "$(summary alive)" = 6
check "the record says the run was secured ($(summary security))" test "$(summary security)" = dds-security
unset SWARM_KEYS SWARM_AGENTS

# --- 5. nothing left behind -------------------------------------------------------------------
swarm_down
label="label=com.docker.compose.project=$project"
check "no container left" test -z "$(docker ps -aq --filter "$label")"
check "no network left" test -z "$(docker network ls -q --filter "$label")"
check "no volume left" test -z "$(docker volume ls -q --filter "$label")"

echo "timings: images ${build_seconds} s (base image if missing, then the build), up -d ${up_seconds} s," \
  "start-up ${startup_seconds} s (up to tick 0 announced), convergence ${convergence_seconds} s" \
  "(tick 0 announced to summary.json, converged at tick ${clean_ticks})"
checks_end "docker swarm test"
