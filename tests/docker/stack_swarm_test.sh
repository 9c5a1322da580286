#!/usr/bin/env bash
# The swarm as a Docker Swarm mode stack (docker/stack.yml) end to end, on this machine's engine:
#   1. build the images if missing; bad discovery settings stop a container with status 2, saying why;
#   2. make this engine a single-node swarm if it is in none;
#   3. deploy the stack with 20 agent replicas: the processes find the two discovery servers by name, the
#      swarm converges with 20 alive, discovery through the servers;
#   4. deploy it again with 20 % kernel loss in every agent task (told apart by their DSCP mark), kill 2
#      agent containers after tick 0: the monitor reports each lost, the 18 others converge, and the loss
#      the agents measured is the kernel's 20 %;
#   5. remove the stack: no service, container, network, volume or secret of it is left, and the swarm is
#      left only if this test started it.
# Exits 77 (ctest: skipped) with the reason when no Docker engine answers or Swarm mode cannot start.
# Usage: tests/docker/stack_swarm_test.sh [REPOSITORY_ROOT]
set -euo pipefail
# Pipes end in `sed -n`, never `head` (see compose_swarm_test.sh).

root="$(cd "${1:-$(dirname "${BASH_SOURCE[0]}")/../..}" && pwd)"
skip() {
  echo "SKIPPED: $*"
  exit 77
}
command -v python3 >/dev/null || skip "python3 is needed to read summary.json"
stack="swarm-dvf-test-$$"
scratch="$(mktemp -d /tmp/swarm-stack-test-XXXXXX)"
# shellcheck source=../../docker/stack_session.sh
source "$root/docker/stack_session.sh"
# A subnet and a port of the test's own, so that a stack the user has deployed is not disturbed.
export SWARM_NET="${SWARM_TEST_NET:-10.79}"
SWARM_WEB_PORT="$(free_port)"
export SWARM_WEB_PORT SWARM_SCENARIO=circle SWARM_MAX_SECONDS=600
unset SWARM_KERNEL_LOSS SWARM_KERNEL_DELAY SWARM_KERNEL_JITTER SWARM_LOSS SWARM_LATENCY SWARM_JITTER SWARM_DOMAIN
agents=20
killed=2

# shellcheck source=checks.sh
source "$root/tests/docker/checks.sh"
fatal() {
  echo "FAILED: $*"
  world_logs 2>&1 | tail -40 || true
  docker service ps --no-trunc "${stack}_agent" 2>&1 | sed -n 1,8p || true
  exit 1
}
cleanup() {
  swarm_down || true
  stack_leave || true
  rm -rf "$scratch"
}
trap cleanup EXIT

echo "== docker stack test: stack $stack, network $SWARM_NET.0.0/16, dashboard port $SWARM_WEB_PORT"
build_images || fatal "the images did not build (docker/base-image.sh, docker/Dockerfile)"

# --- 1. bad discovery settings ----------------------------------------------------------------
status=0
out="$(docker run --rm -e SWARM_DISCOVERY=nowhere-0:11811 -e SWARM_DISCOVERY_WAIT=2 "$image" agent 2>&1)" || status=$?
check "an unknown discovery server stops the agent with status 2 ($status)" test "$status" -eq 2
check "... naming it" has "$out" "SWARM_DISCOVERY: nowhere-0 did not resolve within 2 s"
status=0
out="$(docker run --rm -e SWARM_SUBNET=10.254.0.0/16 "$image" discovery 2>&1)" || status=$?
check "a task not on SWARM_SUBNET stops with status 2 ($status)" test "$status" -eq 2
check "... saying so" has "$out" "no IPv4 address in SWARM_SUBNET=10.254.0.0/16"

# --- 2. a swarm to deploy to -------------------------------------------------------------------
stack_find || skip "$stack_problem"
echo "swarm mode: $([ "$swarm_started" -eq 1 ] && echo "started a single-node swarm" || echo "this engine's swarm")"

# --- 3. a clean run of 20 replicas -------------------------------------------------------------
started="$(now)"
swarm_up $agents || fatal "stack deploy failed"
wait_for_start 240 >/dev/null || fatal "the stack's world did not start the run"
startup_seconds="$(seconds_since "$started")"
check "the world had all $agents agents join" grep -q "$agents of $agents agents joined" <(world_logs 2>&1)
check "the world found the discovery servers by name" \
  grep -q -- '--discovery-server discovery-0:11811 --discovery-server discovery-1:11811' <(world_logs 2>&1)
ticking="$(now)"
wait_for_record 300 clean || fatal "no record of the clean run"
record_seconds="$(seconds_since "$ticking")"
check "the swarm converged (convergence_tick $(summary convergence_tick))" test "$(summary convergence_tick)" != null
check "$agents agents alive at the end ($(summary alive))" test "$(summary alive)" = $agents
check "discovery went through the servers ($(summary discovery))" test "$(summary discovery)" = server
check "no loss without impairment (measured $(summary agent_loss_rate))" between 0 "$(summary agent_loss_rate)" 0.02
swarm_down || fatal "the clean stack did not go away"

# --- 4. kernel loss by DSCP mark, and agents killed -------------------------------------------
export SWARM_KERNEL_LOSS=20%
swarm_up $agents || fatal "stack deploy failed"
delay="$(wait_for_start 240)" || fatal "the impaired stack's world did not start the run"
kill_agents_after_start $killed "$delay" || fatal "could not kill agents of the impaired stack"
echo "killed the agent containers of agents ${victims[*]}"
check "an agent marks the UDP it sends" \
  sh -c "docker exec $survivor iptables -t mangle -S SWARM-MARK | grep -q -- '! -o lo -p udp -j DSCP --set-dscp 0x0b'"
check "an agent's kernel drops 20 % of the marked UDP it receives" \
  sh -c "docker exec $survivor iptables -S SWARM-IMPAIR | grep -q -- '! -i lo -p udp -m dscp --dscp 0x0b -m statistic --mode random --probability 0.2'"
wait_for_record 300 impaired || fatal "no record of the impaired run"
check_victims_lost
check "the other $((agents - killed)) converged (convergence_tick $(summary convergence_tick))" test "$(summary convergence_tick)" != null
check "$((agents - killed)) agents alive at the end ($(summary alive))" test "$(summary alive)" = $((agents - killed))
loss="$(summary agent_loss_rate)"
check "the agents measured the kernel's 20 % loss ($loss)" between 0.17 "$loss" 0.23
unset SWARM_KERNEL_LOSS

# --- 5. nothing left behind -------------------------------------------------------------------
swarm_down || true
label="label=com.docker.stack.namespace=$stack"
check "no service left" test -z "$(docker service ls -q --filter "$label" 2>/dev/null)"
check "no container left" test -z "$(docker ps -aq --filter "$label")"
check "no network left" test -z "$(docker network ls -q --filter "$label")"
check "no volume left" test -z "$(docker volume ls -q --filter "name=${stack}_")"
check "no secret left" test -z "$(docker secret ls -q --filter "$label" 2>/dev/null)"
was_started=$swarm_started
left=0
stack_leave || left=$?
if [ "$was_started" -eq 1 ]; then
  check "the swarm this test started is gone" test "$(docker info --format '{{.Swarm.LocalNodeState}}')" = inactive
  # An endpoint the engine never releases is the engine's fault, said as a warning rather than failed.
  [ "$gwbridge_was_there" -eq 1 ] || [ "$left" -ne 0 ] ||
    check "and so is the docker_gwbridge network it made" sh -c '! docker network inspect docker_gwbridge >/dev/null 2>&1' 
else
  check "the swarm that was there is still there" test "$(docker info --format '{{.Swarm.LocalNodeState}}')" = active
fi

echo "timings: stack deploy to tick 0 announced ${startup_seconds} s, tick 0 to summary.json ${record_seconds} s ($agents replicas)"
checks_end "docker stack test"
