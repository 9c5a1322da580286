#!/usr/bin/env bash
# docker/cluster.sh end to end, on this machine's engine:
#   1. bad input: a node count out of 2..9 is refused with status 2;
#   2. an up that fails half-way (a container of somebody else's holds node 2's name) removes what it made
#      and nothing else;
#   3. up 3: three node containers whose engines form one swarm, node 1 the manager and two workers, the
#      swarm-dvf image loaded in each; a second up is refused while it is up;
#   4. the swarm runs the image on every node: a global service's task completes on each of the three,
#      without a registry;
#   5. docker/stack.yml with 30 agents on the cluster, six runs:
#      a. clean: spread 10 / 10 / 10 over the nodes, the discovery servers on two nodes, all joined and
#         alive, converged, coverage within 3 points of swarm sim on the same scenario and seed, the record
#         naming each robot's node and every pair of nodes hearing each other;
#      b. cuts of the overlay's VXLAN between nodes 2 and 3: of 3 s with a discovery server on a cut node and
#         of 10 s with both on node 1, reported as a cut between those two nodes and healed, each side hearing
#         itself throughout, nothing else cut and no robot lost; and of 10 s with a server on a cut node,
#         past the lease: every robot that server's dispose took from the monitor heard again (the monitor
#         makes its participant again) and alive at the end;
#      c. kernel loss of 20 % by mark in the agent tasks: measured from node to node as within one;
#      d. node 3 killed: its robots lost within 2 s, the rest converge, the node marked down, nothing
#         restarted that the stack does not restart;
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
  [ "${#neighbour_table_restore[@]}" -eq 0 ] || "${neighbour_table_restore[@]}"
}
neighbour_table_restore=()
trap cleanup EXIT
# 30 agents, the world, the monitor, two discovery servers and the three nodes.
neighbour_table_fit 37 || skip "the kernel's neighbour table is too small for the cluster and cannot be raised here"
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
node1="$SWARM_CLUSTER_NAME-node-1"
in_manager() { "$cluster" exec 1 "$@"; }
# deploy NAME SCENARIO ROLE VAR=VALUE...: docker/stack.yml as stack dvf on the manager, 30 agents, the
# run's record in /runs/NAME of the monitor's volume; discovery-0 on the manager, discovery-1 on a node of
# role ROLE.
deploy() {
  local name="$1" scenario="$2" role="$3"
  shift 3
  local env=(-e SWARM_AGENTS=30 -e SWARM_SCENARIO="$scenario" -e SWARM_MAX_SECONDS=300 -e SWARM_RUN="$name"
    -e SWARM_DISCOVERY_1_ROLE="$role")
  local pair
  for pair in "$@"; do env+=(-e "$pair"); done
  docker exec -i "${env[@]}" "$node1" \
    docker stack deploy --resolve-image never -c - dvf <"$root/docker/stack.yml" >"$scratch/deploy-$name.log" 2>&1 ||
    { cat "$scratch/deploy-$name.log"; echo "FAILED: docker stack deploy on the cluster"; exit 1; }
}
monitor_container() { in_manager docker ps -aq --filter label=com.docker.swarm.service.name=dvf_monitor | sed -n 1p; }
# The events the monitor has logged so far.
events_so_far() { in_manager sh -c "docker exec $(monitor_container) cat /runs/$1/events.log" 2>/dev/null || true; }
# wait_for_event NAME TEXT SECONDS
wait_for_event() {
  local until=$(($(date +%s) + $3))
  until events_so_far "$1" | grep -q -- "$2"; do
    [ "$(date +%s)" -lt "$until" ] || return 1
    sleep 1
  done
}
# Waits up to 300 s for the monitor's task to end; prints its state.
wait_for_monitor_end() {
  local until=$(($(date +%s) + 300)) state=""
  while [ "$(date +%s)" -lt "$until" ]; do
    state="$(in_manager docker service ps dvf_monitor --format '{{.CurrentState}}' | sed -n 1p)"
    case "$state" in Complete* | Failed* | Rejected*) break ;; esac
    sleep 2
  done
  echo "$state"
}
# collect NAME: the record of run NAME off the manager (docker/cluster.sh runs); sets run.
collect() {
  rm -rf "$scratch/runs"
  "$cluster" runs dvf "$scratch/runs" >/dev/null || true
  run="$scratch/runs/$1"
  [ -f "$run/summary.json" ]
}
# Removes the stack and waits for its tasks and network to be gone from every node still up.
remove_stack() {
  in_manager docker stack rm dvf >/dev/null
  local until=$(($(date +%s) + 90)) n left
  while [ "$(date +%s)" -lt "$until" ]; do
    left=0
    for n in 1 2 3; do
      [ "$(docker inspect -f '{{.State.Running}}' "$SWARM_CLUSTER_NAME-node-$n")" = true ] || continue
      left=$((left + $("$cluster" exec "$n" sh -c 'docker ps -aq --filter label=com.docker.stack.namespace=dvf; docker network ls -q --filter name=dvf_swarm' | wc -l)))
    done
    [ "$left" -eq 0 ] && return 0
    sleep 1
  done
  echo "FAILED: the stack's tasks or network still there 90 s after docker stack rm"
  exit 1
}
# pair_field FROM TO FIELD: summary.json's between_nodes field for that pair ("none" when there is no row).
pair_field() {
  python3 - "$run/summary.json" "$@" <<'PY'
import json, sys
rows = json.load(open(sys.argv[1]))["network"]["between_nodes"]
row = [r for r in rows if r["from"] == sys.argv[2] and r["to"] == sys.argv[3]]
print(row[0][sys.argv[4]] if row else "none")
PY
}
robots_on() { python3 -c "import json; print(' '.join(map(str, json.load(open('$run/summary.json'))['network']['nodes'].get('$1', []))))"; }
nodes=(node-1 node-2 node-3)
figures=""
# The host's CPU time so far, busy and all, in clock ticks (/proc/stat), for the share a run used.
cpu_ticks() { awk '/^cpu / { print $2 + $3 + $4 + $7 + $8 + $9, $2 + $3 + $4 + $5 + $6 + $7 + $8 + $9 }' /proc/stat; }

# 5a. A clean run: the scheduler spreads the agents 10 / 10 / 10, they find the two discovery servers by
# name over the overlay between the nodes, join and converge, the coverage is the simulator's on the same
# scenario and seed, and every node hears every other.
read -r busy_before all_before <<<"$(cpu_ticks)"
deploy clean circle worker SWARM_DOMAIN=1
dashboard="http://$SWARM_CLUSTER_NET.11:8080/api/state"
state=""
if wait_for_event clean "all_joined" 240; then
  state="$(python3 -c "import urllib.request; print(urllib.request.urlopen('$dashboard', timeout=5).read().decode())" 2>&1 || true)"
fi
check "the dashboard on node 1's address answers the host with the 30 robots ($dashboard)" \
  python3 -c "import json,sys; sys.exit(0 if len(json.loads(sys.argv[1])['robots']) == 30 else 1)" "$state"
monitor_state="$(wait_for_monitor_end)"
read -r busy_after all_after <<<"$(cpu_ticks)"
host_cpu="$(((busy_after - busy_before) * 100 / (all_after - all_before))) % of the host's cores from deploy to the monitor's end"
placement="$(in_manager docker service ps dvf_agent --format '{{.Node}}' | sort | uniq -c | awk '{print $2 "=" $1}' | tr '\n' ' ')"
check "the 30 agents spread over the three nodes ($placement)" test "$placement" = "node-1=10 node-2=10 node-3=10 "
servers="$(for s in 0 1; do in_manager docker service ps "dvf_discovery-$s" --format '{{.Node}}' | sed -n 1p; done | tr '\n' ' ')"
check "the two discovery servers on two nodes ($servers)" test "$(tr ' ' '\n' <<<"$servers" | sort -u | grep -c node)" -eq 2
check "the monitor ended the run ($monitor_state)" has "$monitor_state" "Complete"
if collect clean; then
  check "the swarm across the nodes converged (convergence_tick $(summary convergence_tick))" \
    test "$(summary convergence_tick)" != null
  check "all 30 alive at the end ($(summary alive))" test "$(summary alive)" = 30
  "$swarm" sim circle --agents 30 --seed "$(summary seed)" --out "$scratch/sim" >"$scratch/sim.log" 2>&1
  sim_coverage="$(python3 -c "import json; print(json.load(open('$scratch/sim/summary.json'))['coverage_rate'])")"
  check "coverage within 3 points of swarm sim's ($(summary coverage_rate) against $sim_coverage)" \
    python3 -c "import sys; sys.exit(abs($(summary coverage_rate) - $sim_coverage) > 0.03)"
  for node in "${nodes[@]}"; do
    check "the record puts 10 robots on $node ($(robots_on "$node"))" test "$(wc -w <<<"$(robots_on "$node")")" -eq 10
  done
  figures=" all heard $(summary all_joined_seconds) s after the monitor started; delivery $(summary in_range_delivery);\
 beacon age at the monitor p50 $(summary beacon_age_p50_ms) ms, p99 $(summary beacon_age_p99_ms) ms; $host_cpu;"
  for from in "${nodes[@]}"; do
    for to in "${nodes[@]}"; do
      delivery="$(pair_field "$from" "$to" delivery)"
      # At least 90 %: a pair has a few dozen samples in a run this short, and the monitor and the agents
      # place a moving robot at the edge of d_max each from its own beacon (99 % over the whole swarm).
      check "beacons from $from reach the robots on $to (delivery $delivery)" between 0.9 "$delivery" 1
      figures="$figures $from>$to $delivery $(pair_field "$from" "$to" beacon_age_mean_ms) ms;"
    done
  done
else
  check "the monitor's record came off node 1" false
fi
remove_stack

# 5b. Cuts between node 2 and node 3: their VXLAN to each other dropped in the nodes' own namespaces, once
# the swarm runs, then let through again. Both ways, the monitor reports the cut between the two nodes and
# its heal, the robots on each side keep hearing their own side, no other pair of nodes is cut and the
# monitor (on node 1) loses no robot: a 3 s cut with discovery-1 on a cut node, a 10 s one with both servers
# on node 1. A cut longer than the participants' lease (5 s) with a server on a cut node makes that server
# dispose the other side's participants to every client (docs/orchestrators.md, "A cut between nodes"): the
# monitor may lose them, and then makes its participant again and hears every robot again before the run
# ends. The agents of the third node lose them too, and each that lost a neighbour surely in reach and does
# not hear it again makes its participant again: every pair of nodes cut is heard again before the end.
vxlan_rule() {  # vxlan_rule -I|-D NODE OTHER: drop (or stop dropping) NODE's overlay traffic to OTHER
  "$cluster" exec "$2" iptables "$1" OUTPUT -d "$SWARM_CLUSTER_NET.$((10 + $3))" -p udp --dport 4789 -j DROP
}
# cut_run NAME DOMAIN SECONDS ROLE: a run with a cut of SECONDS, discovery-1 on a node of role ROLE. On
# paper/p10, whose area grows until tick 150 and whose 30 robots take about 400 ticks to converge (swarm
# sim), so the run goes on well after the heal (circle's converge in about 80).
cut_run() {
  deploy "$1" paper/p10 "$4" SWARM_DOMAIN="$2" SWARM_MAX_TICKS=450
  local disposed=false
  [ "$3" -lt 5 ] || [ "$4" = manager ] || disposed=true
  if wait_for_event "$1" "all_joined" 240; then
    sleep 5
    vxlan_rule -I 2 3 && vxlan_rule -I 3 2
    sleep "$3"
    vxlan_rule -D 2 3 && vxlan_rule -D 3 2
  else
    check "the $1 run's robots all joined" false
  fi
  monitor_state="$(wait_for_monitor_end)"
  check "the monitor ended the $1 run ($monitor_state)" has "$monitor_state" "Complete"
  if collect "$1"; then
    for pair in "node-2 to=node-3" "node-3 to=node-2"; do
      cut="$(grep "nodes_cut from=$pair " "$run/events.log" || true)"
      check "the monitor reported the cut from=$pair (${cut:-no such event})" test -n "$cut"
      healed="$(grep "nodes_heard from=$pair " "$run/events.log" || true)"
      $disposed || check "... and its heal (${healed:-no such event})" test -n "$healed"
    done
    others="$(grep -o "nodes_cut from=[^ ]* to=[^ ]*" "$run/events.log" |
      grep -v -e "from=node-2 to=node-3" -e "from=node-3 to=node-2" | sort -u || true)"
    $disposed || check "no other pair of nodes reported cut (${others:-none})" test -z "$others"
    for node in node-2 node-3; do
      delivery="$(pair_field "$node" "$node" delivery)"
      check "the robots on $node kept hearing each other (delivery $delivery)" between 0.9 "$delivery" 1
    done
    delivery="$(pair_field node-2 node-3 delivery)"
    check "the record shows the loss from node-2 to node-3 (delivery $delivery)" between 0 "$delivery" 0.95
    lost="$(grep -c " lost agent=" "$run/events.log" || true)"
    renewed="$(grep -o "participant made again.*" "$run/events.log" || true)"
    if ! $disposed; then
      check "the monitor lost none of the robots ($lost lost events)" test "$lost" -eq 0
    elif [ "$lost" -gt 0 ]; then
      # Heard again through the agents' new participants, or through its own.
      rejoined="$(grep -c " rejoin agent=" "$run/events.log" || true)"
      check "the monitor, having lost $lost robots to the server's dispose, heard $rejoined of them again or made its participant again (${renewed:-no such event})" \
        test "$rejoined" -ge "$lost" -o -n "$renewed"
    fi
    if $disposed; then
      local cut_pairs unhealed="" pair last moved
      cut_pairs="$(grep -o "nodes_cut from=[^ ]* to=[^ ]*" "$run/events.log" | sed 's/nodes_cut //' | sort -u)"
      while read -r pair; do
        [ -n "$pair" ] || continue
        # The pair's last word: heard again, or still cut when the run ended.
        last="$(grep -o "nodes_[a-z]* $pair" "$run/events.log" | tail -n 1)"
        case "$last" in nodes_heard*) ;; *) unhealed="$unhealed ($pair)" ;; esac
      done <<<"$cut_pairs"
      cut_pairs="$(echo "$cut_pairs" | sed 's/.*/(&)/' | tr '\n' ' ')"
      check "every pair of nodes cut was heard again (cut: ${cut_pairs:-none}; not heard again:${unhealed:- none})" \
        test -z "$unhealed"
      moved="$(in_manager docker service logs dvf_agent 2>&1 | grep -c "making its participant again" || true)"
      figures="$figures $1: pairs cut ${cut_pairs:-none}, $moved agents made their participant again;"
    fi
    check "every robot alive at the end ($(summary alive))" test "$(summary alive)" = 30
    check "none left unheard at the end ($(summary unheard_since_restart))" test "$(summary unheard_since_restart)" = "[]"
    figures="$figures $1: $lost lost, ${renewed:-no new participant};"
  else
    check "the $1 run's record came off node 1" false
  fi
  remove_stack
}
cut_run cut 2 3 worker
cut_run long-cut 5 10 manager
cut_run long-cut-server 6 10 worker

# 5c. Kernel loss by mark inside the agent tasks, measured across nodes as within one. Each pair of nodes has
# a ninth of the run's beacons, and the agents count a gap only right after hearing its sender: the runs
# here measured 0.17 to 0.20 per pair, so the bounds are wider than the single-node stack test's.
deploy loss circle worker SWARM_DOMAIN=3 SWARM_KERNEL_LOSS=20%
monitor_state="$(wait_for_monitor_end)"
check "the monitor ended the run with kernel loss ($monitor_state)" has "$monitor_state" "Complete"
if collect loss; then
  for pair in "node-1 node-1" "node-2 node-1" "node-3 node-2" "node-1 node-3"; do
    # shellcheck disable=SC2086  # the pair is two words
    rate="$(pair_field $pair loss_rate)"
    # shellcheck disable=SC2086
    check "the agents measured the kernel's 20 % loss from ${pair% *} to ${pair#* } ($rate, $(pair_field $pair heard) of $(pair_field $pair expected) in-range heard fresh)" \
      between 0.12 "$rate" 0.28
  done
else
  check "the kernel-loss run's record came off node 1" false
fi
remove_stack

# 5d. Node 3 killed (docker kill of its container) once the swarm runs: its robots reported lost within 2 s,
# the other 20 converge and the run ends with its summary; the swarm marks node 3 down and restarts no
# robot and no world or monitor (a discovery server on node 3 comes back elsewhere: the stack asks for it).
deploy kill circle worker SWARM_DOMAIN=4 SWARM_MAX_TICKS=400
killed_ns=0
if wait_for_event kill "all_joined" 240; then
  sleep 2
  on_node3="$(in_manager docker service ps dvf_agent --filter node=node-3 --format '{{.ID}}' | wc -l)"
  killed_ns="$(date +%s%N)"
  docker kill "$SWARM_CLUSTER_NAME-node-3" >/dev/null
else
  check "the kill run's robots all joined" false
fi
until=$(($(date +%s) + 60))
state3=""
while [ "$(date +%s)" -lt "$until" ]; do
  state3="$(in_manager docker node ls --format '{{.Hostname}} {{.Status}}' | grep '^node-3 ' || true)"
  [ "$state3" = "node-3 Down" ] && break
  sleep 1
done
check "the swarm marks node 3 down ($state3)" test "$state3" = "node-3 Down"
monitor_state="$(wait_for_monitor_end)"
check "the monitor ended the run without node 3 ($monitor_state)" has "$monitor_state" "Complete"
tasks="$(in_manager docker service ps dvf_agent -q | wc -l) $(in_manager docker service ps dvf_world -q | wc -l) $(in_manager docker service ps dvf_monitor -q | wc -l)"
check "no agent, world or monitor task started again (tasks: $tasks)" test "$tasks" = "30 1 1"
if collect kill; then
  victims=()
  read -r -a victims <<<"$(robots_on node-3)"
  check "node 3 ran 10 robots (${victims[*]}; $on_node3 agent tasks)" test "${#victims[@]}" -eq 10
  late="" slowest_ms=0
  for id in "${victims[@]}"; do
    lost_ns="$(grep -o "wall_ns=[0-9]* .* lost agent=$id " "$run/events.log" | sed -n 's/wall_ns=\([0-9]*\).*/\1/p' | sed -n 1p)"
    if [ -z "$lost_ns" ] || [ $((lost_ns - killed_ns)) -gt 2000000000 ]; then
      late="$late $id"
    elif [ $(((lost_ns - killed_ns) / 1000000)) -gt "$slowest_ms" ]; then
      slowest_ms=$(((lost_ns - killed_ns) / 1000000))
    fi
  done
  check "each of node 3's robots reported lost within 2 s of the kill (the last after $slowest_ms ms; late or never:${late:- none})" test -z "$late"
  check "the other 20 converged (convergence_tick $(summary convergence_tick))" test "$(summary convergence_tick)" != null
  check "20 alive at the end ($(summary alive))" test "$(summary alive)" = 20
else
  check "the kill run's record came off node 1" false
fi

# --- 6. down -----------------------------------------------------------------------------------
"$cluster" down >"$scratch/down.log" 2>&1
check "down leaves no node container, network or cgroup ($(leftovers | tr '\n' ' '))" test -z "$(leftovers)"
echo "timings: up 3 nodes $up_seconds s (images built or cached, loaded into each node)"
echo "figures:$figures (the clean run from>to: delivery, agents' mean beacon age)"
checks_end "docker cluster test"
