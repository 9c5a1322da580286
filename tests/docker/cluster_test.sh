#!/usr/bin/env bash
# docker/cluster.sh end to end, on this machine's engine:
#   1. bad input: a node count out of 2..9 is refused with status 2;
#   2. an up that fails half-way (a container of somebody else's holds node 2's name) removes what it made
#      and nothing else;
#   3. up 3: three node containers whose engines form one swarm, node 1 the manager and two workers, the
#      swarm-dvf image loaded in each; a second up is refused while it is up;
#   4. the swarm runs the image on every node: a global service's task completes on each of the three,
#      without a registry;
#   5. down: no node container, network or node cgroup is left.
# Exits 77 (ctest: skipped) with the reason when no Docker engine answers or node containers cannot run here.
# Usage: tests/docker/cluster_test.sh [REPOSITORY_ROOT]
set -euo pipefail
# Pipes end in `sed -n`, never `head` (see compose_swarm_test.sh).

root="$(cd "${1:-$(dirname "${BASH_SOURCE[0]}")/../..}" && pwd)"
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

# --- 5. down -----------------------------------------------------------------------------------
"$cluster" down >"$scratch/down.log" 2>&1
check "down leaves no node container, network or cgroup ($(leftovers | tr '\n' ' '))" test -z "$(leftovers)"
echo "timings: up 3 nodes $up_seconds s (images built or cached, loaded into each node)"
checks_end "docker cluster test"
