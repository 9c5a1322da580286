# Shell functions for driving docker/stack.yml from a script, shared by the stack test
# (tests/docker/stack_swarm_test.sh) and the benchmark (bench/docker_swarm.sh --stack). Sourced, not run.
# The caller sets: root (the repository), stack (the stack's name), scratch (a folder).
# shellcheck source=session.sh
source "$root/docker/session.sh"

# Makes sure this engine is a Swarm mode manager: one that is not in a swarm becomes a single-node swarm
# (swarm_started=1: stack_leave undoes it); one that is a worker, or in a broken swarm, is not touched.
# Without an engine, or where Swarm mode cannot start, sets stack_problem to why and returns 1.
stack_find() {
  stack_problem=""
  swarm_started=0
  if ! command -v docker >/dev/null; then
    stack_problem="no docker command"
  elif ! docker info >/dev/null 2>&1; then
    stack_problem="no Docker engine answers (docker info failed)"
  else
    case "$(docker info --format '{{.Swarm.LocalNodeState}} {{.Swarm.ControlAvailable}}')" in
      "active true") ;;
      "inactive "*)
        # swarm init makes docker_gwbridge, which leaving the swarm keeps: stack_leave removes it if it is ours.
        gwbridge_was_there=0
        docker network inspect docker_gwbridge >/dev/null 2>&1 && gwbridge_was_there=1
        if docker swarm init --advertise-addr 127.0.0.1 >"$scratch/swarm-init.log" 2>&1; then
          swarm_started=1
        else
          stack_problem="docker swarm init failed: $(tail -n1 "$scratch/swarm-init.log")"
        fi
        ;;
      "active false") stack_problem="this engine is a Swarm worker: deploy from a manager" ;;
      *) stack_problem="this engine's swarm is $(docker info --format '{{.Swarm.LocalNodeState}}')" ;;
    esac
  fi
  [ -z "$stack_problem" ]
}

# Leaves the swarm if stack_find started it, and removes the docker_gwbridge network it made: the engine lets
# go of the network's last endpoint some seconds after the leave, so it is asked again for 30 s. Seen once
# here, Engine 20.10.24 kept an endpoint for good ("has active endpoints" with no container on it; a daemon
# restart clears it): then this says so (stack_problem) and returns 1.
stack_leave() {
  local until=$(($(date +%s) + 30))
  if [ "$swarm_started" -eq 1 ]; then
    swarm_started=0
    docker swarm leave --force >/dev/null 2>&1 || true
    [ "$gwbridge_was_there" -eq 0 ] || return 0
    until docker network rm docker_gwbridge >/dev/null 2>&1 || ! docker network inspect docker_gwbridge >/dev/null 2>&1; do
      if [ "$(date +%s)" -ge "$until" ]; then
        stack_problem="the engine kept docker_gwbridge (an endpoint it did not release; restart the daemon to clear it)"
        echo "warning: $stack_problem" >&2
        return 1
      fi
      sleep 1
    done
  fi
  swarm_started=0
}

# Deploys the stack with $1 agent replicas (and the world waiting for exactly that many).
swarm_up() {
  SWARM_AGENTS="$1" SWARM_RUN_ID="${SWARM_RUN_ID:-$stack-$(date +%s)}" docker stack deploy --resolve-image never -c "$root/docker/stack.yml" "$stack" \
    >"$scratch/deploy.log" 2>&1 || { cat "$scratch/deploy.log"; return 1; }
}

# Removes the stack's services, network and volume, waiting until they are gone (stack rm returns first).
swarm_down() {
  local label="label=com.docker.stack.namespace=$stack" until=$(($(date +%s) + 60))
  docker stack rm "$stack" >"$scratch/down.log" 2>&1 || true
  while [ -n "$(docker ps -aq --filter "$label")$(docker network ls -q --filter "$label")" ]; do
    [ "$(date +%s)" -lt "$until" ] || { echo "the stack's containers or network are still there after 60 s" >&2; return 1; }
    sleep 1
  done
  docker volume rm "${stack}_runs" >/dev/null 2>&1 || true
}

task_containers() { docker ps -aq --filter "label=com.docker.swarm.service.name=${stack}_$1"; }
world_logs() { docker service logs --raw "${stack}_world"; }
monitor_container() { task_containers monitor | sed -n 1p; }
agent_containers() { docker ps -q --filter "label=com.docker.swarm.service.name=${stack}_agent"; }
