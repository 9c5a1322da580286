#!/usr/bin/env bash
# docker/cluster.sh end to end, on this machine's engine:
#   1. bad input: a node count out of 2..9 is refused with status 2;
#   2. an up that fails half-way (a container of somebody else's holds node 2's name) removes what it made
#      and nothing else;
#   3. up 3: three node containers whose engines form one swarm, node 1 the manager and two workers, the
#      swarm-dvf image loaded in each; a second up is refused while it is up;
#   4. the swarm runs the image on every node: a global service's task completes on each of the three,
#      without a registry;
#   5. docker/stack.yml with 30 agents on the cluster: spread 10 / 10 / 10 over the nodes, all joined and
#      alive, converged, coverage within 3 points of swarm sim on the same scenario and seed;
#   6. down: no node container, network or node cgroup is left.
# Exits 77 (ctest: skipped) with the reason when no Docker engine answers or node containers cannot run here.
# Usage: tests/docker/cluster_test.sh REPOSITORY_ROOT SWARM_BINARY
set -euo pipefail
# Pipes end in `sed -n`, never `head` (see compose_swarm_test.sh).

root="$(cd "${1:-$(dirname "${BASH_SOURCE[0]}")/../..}" && pwd)"
swarm="${2:-$root/build/bin/swarm}"
skip() {
  echo "SKIPPED: $*"
  exit 77
}
docker info >/dev/null 2>&1 || skip "no Docker engine answers (docker info failed)"
[ "$(id -u)" -eq 0 ] || skip "node containers need root"
export SWARM_CLUSTER_NAME="swarm-dvf-test-cluster-$$" SWARM_CLUSTER_NET="${SWARM_TEST_CLUSTER_NET:-10.76.0}"
cluster="$root/docker/cluster.sh"
scratch="$(mktemp -d /tmp/swarm-cluster-test-XXXXXX)"
# shellcheck source=checks.sh
source "$root/tests/docker/checks.sh"
# shellcheck source=../../docker/session.sh
source "$root/docker/session.sh"  # summary KEY (of $run/summary.json)
cleanup() {
  "$cluster" down >/dev/null 2>&1 || true
  rm -rf "$scratch"
}
trap cleanup EXIT
leftovers() {
  docker ps -aq --filter "label=swarm-dvf.cluster=$SWARM_CLUSTER_NAME" | sed -n 1p
  docker network ls -q --filter "name=^$SWARM_CLUSTER_NAME\$" | sed -n 1p
  find /sys/fs/cgroup -maxdepth 2 -name "$SWARM_CLUSTER_NAME-node-*" 2>/dev/null | sed -n 1p
}
echo "== docker cluster test: cluster $SWARM_CLUSTER_NAME on $SWARM_CLUSTER_NET.0/24"

# --- 1. bad input ------------------------------------------------------------------------------
status=0
out="$("$cluster" up 1 2>&1)" || status=$?
check "up 1 is refused with status 2 ($status)" test "$status" -eq 2
check "... saying what is allowed" has "$out" "up takes 2 to 9 nodes, not 1"

# --- 2. a failed up ----------------------------------------------------------------------------
# A container of somebody else's holds node 2's name: up fails after making the network and node 1.
blocker="$(docker create --name "$SWARM_CLUSTER_NAME-node-2" swarm-dvf:latest help)"
status=0
"$cluster" up 2 >"$scratch/failed-up.log" 2>&1 || status=$?
check "an up that cannot make node 2 fails ($status)" test "$status" -ne 0
check "... and removes what it made ($(leftovers | tr '\n' ' '))" test -z "$(leftovers)"
check "... and nothing it did not make" sh -c "docker inspect $blocker >/dev/null"
docker rm -f "$blocker" >/dev/null

# --- 3. up 3 -----------------------------------------------------------------------------------
started=$(date +%s)
if ! "$cluster" up 3 >"$scratch/up.log" 2>&1; then
  cat "$scratch/up.log"
  if grep -q "engine did not answer" "$scratch/up.log"; then
    skip "a Docker engine does not run inside a container on this machine (above)"
  fi
  echo "FAILED: docker/cluster.sh up 3"
  exit 1
fi
up_seconds=$(($(date +%s) - started))
cat "$scratch/up.log"
table="$("$cluster" status)"
check "3 nodes running" test "$(grep -c ' running ' <<<"$table")" -eq 3
check "node 1 the manager, two workers" \
  test "$(grep -c ' manager ' <<<"$table") $(grep -c ' worker ' <<<"$table")" = "1 2"
check "each node in the swarm" test "$(grep -c ' active ' <<<"$table")" -eq 3
image_id="$(docker image inspect -f '{{.Id}}' swarm-dvf:latest | cut -c8-19)"
check "the swarm-dvf image ($image_id) loaded in each" test "$(grep -c " $image_id\$" <<<"$table")" -eq 3
nodes="$("$cluster" exec 1 docker node ls --format '{{.Hostname}} {{.Status}}' | sort | tr '\n' ' ')"
check "the manager sees node-1, node-2 and node-3 Ready ($nodes)" test "$nodes" = "node-1 Ready node-2 Ready node-3 Ready "
status=0
"$cluster" up 3 >"$scratch/again.log" 2>&1 || status=$?
check "a second up is refused while the cluster is up ($status)" test "$status" -eq 1

# --- 4. the image runs on every node -------------------------------------------------------------
"$cluster" exec 1 docker service create --detach --no-resolve-image --name probe --mode global --restart-condition none \
  swarm-dvf:latest help >/dev/null
until=$(($(date +%s) + 90))
done_on=""
while [ "$(date +%s)" -lt "$until" ]; do
  done_on="$("$cluster" exec 1 docker service ps probe \
    --format "{{.Node}} {{.CurrentState}}" | grep -o '^node-[0-9] Complete' | sort -u | tr '\n' ' ' || true)"
  [ "$done_on" = "node-1 Complete node-2 Complete node-3 Complete " ] && break
  sleep 1
done
check "a global service's task completed on each node ($done_on)" \
  test "$done_on" = "node-1 Complete node-2 Complete node-3 Complete "

# --- 5. the stack across the nodes ---------------------------------------------------------------
# docker/stack.yml deployed on the manager with 30 agents: the scheduler spreads them 10 / 10 / 10, they
# find the two discovery servers by name over the overlay between the nodes, join and converge, and the
# coverage is the simulator's on the same scenario and seed.
node1="$SWARM_CLUSTER_NAME-node-1"
docker exec -i -e SWARM_AGENTS=30 -e SWARM_SCENARIO=circle -e SWARM_MAX_SECONDS=300 "$node1" \
  docker stack deploy --resolve-image never -c - dvf <"$root/docker/stack.yml" >"$scratch/deploy.log" 2>&1 ||
  { cat "$scratch/deploy.log"; echo "FAILED: docker stack deploy on the cluster"; exit 1; }
until=$(($(date +%s) + 300))
monitor_state=""
while [ "$(date +%s)" -lt "$until" ]; do
  monitor_state="$("$cluster" exec 1 docker service ps dvf_monitor --format '{{.CurrentState}}' | sed -n 1p)"
  case "$monitor_state" in Complete* | Failed* | Rejected*) break ;; esac
  sleep 2
done
placement="$("$cluster" exec 1 docker service ps dvf_agent --format '{{.Node}}' | sort | uniq -c | awk '{print $2 "=" $1}' | tr '\n' ' ')"
check "the 30 agents spread over the three nodes ($placement)" test "$placement" = "node-1=10 node-2=10 node-3=10 "
check "the monitor ended the run ($monitor_state)" has "$monitor_state" "Complete"
monitor="$("$cluster" exec 1 docker ps -aq --filter label=com.docker.swarm.service.name=dvf_monitor | sed -n 1p)"
"$cluster" exec 1 sh -c "rm -rf /tmp/runs && docker cp $monitor:/runs /tmp/runs" >/dev/null 2>&1 || true
docker cp "$node1:/tmp/runs" "$scratch/runs" >/dev/null 2>&1 || true
run="$(dirname "$(find "$scratch/runs" -name summary.json 2>/dev/null | sed -n 1p)")"
if [ -f "$run/summary.json" ]; then
  check "the swarm across the nodes converged (convergence_tick $(summary convergence_tick))" \
    test "$(summary convergence_tick)" != null
  check "all 30 alive at the end ($(summary alive))" test "$(summary alive)" = 30
  "$swarm" sim circle --agents 30 --seed "$(summary seed)" --out "$scratch/sim" >"$scratch/sim.log" 2>&1
  sim_coverage="$(python3 -c "import json; print(json.load(open('$scratch/sim/summary.json'))['coverage_rate'])")"
  check "coverage within 3 points of swarm sim's ($(summary coverage_rate) against $sim_coverage)" \
    python3 -c "import sys; sys.exit(abs($(summary coverage_rate) - $sim_coverage) > 0.03)"
else
  check "the monitor's record came off node 1" false
fi

# --- 6. down -----------------------------------------------------------------------------------
"$cluster" down >"$scratch/down.log" 2>&1
check "down leaves no node container, network or cgroup ($(leftovers | tr '\n' ' '))" test -z "$(leftovers)"
echo "timings: up 3 nodes $up_seconds s (images built or cached, loaded into each node)"
checks_end "docker cluster test"
