# Shell functions for driving docker/compose.yml from a script, shared by the swarm test
# (tests/docker/compose_swarm_test.sh) and the benchmark (bench/docker_swarm.sh). Sourced, not run.
# The caller sets: root (the repository), project (the Compose project name), scratch (a folder).
# shellcheck source=session.sh
source "$root/docker/session.sh"

# Sets compose=(...) to the Compose command: $SWARM_COMPOSE ("docker-compose" or "docker compose"), else
# v2 or later where installed, else v1. Without an engine or a tool, sets compose_problem to why and returns 1.
compose_find() {
  compose_problem=""
  if ! command -v docker >/dev/null; then
    compose_problem="no docker command"
  elif ! docker info >/dev/null 2>&1; then
    compose_problem="no Docker engine answers (docker info failed)"
  elif [ -n "${SWARM_COMPOSE:-}" ]; then
    read -ra compose <<<"$SWARM_COMPOSE"
    "${compose[@]}" version >/dev/null 2>&1 || compose_problem="SWARM_COMPOSE=$SWARM_COMPOSE does not run"
  elif docker compose version >/dev/null 2>&1; then
    compose=(docker compose)
  elif command -v docker-compose >/dev/null; then
    compose=(docker-compose)
  else
    compose_problem="neither \`docker compose\` (v2) nor docker-compose (v1) is installed"
  fi
  [ -z "$compose_problem" ]
}

dc() { "${compose[@]}" -p "$project" -f "$root/docker/compose.yml" "$@"; }

# Removes the project's containers, network and volume.
swarm_down() {
  dc down -v --remove-orphans --timeout 5 >"$scratch/down.log" 2>&1 || cat "$scratch/down.log"
}

world_logs() { dc logs --no-color world; }
monitor_container() { dc ps -a -q monitor; }
agent_containers() { dc ps -q agent; }
# Starts the swarm with $1 agent containers (the world counts who joins, unless SWARM_AGENTS is set).
# Every swarm it starts is told a run id of its own (docs/dds.md, "Run identity").
swarm_up() { SWARM_RUN_ID="${SWARM_RUN_ID:-$project-$(date +%s)}" dc up -d --scale agent="$1"; }
