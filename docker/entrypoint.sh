#!/bin/sh
# Entrypoint of the swarm-dvf image. `world`, `monitor`, `agent` and `discovery` start that process of a
# container swarm (docker/compose.yml, docker/stack.yml) over UDP, configured by environment variables
# (docker/README.md lists them); any other command runs as given (`swarm sim circle`, `bash`).
set -eu

role="${1:-help}"
data=/opt/swarm-dvf

fail() {
  echo "entrypoint: $*" >&2
  exit 2
}

usage() {
  cat <<'EOF'
swarm-dvf image: docker run IMAGE world|monitor|agent|discovery   (normally through docker/compose.yml
                                                                  or docker/stack.yml)
                 docker run IMAGE swarm sim circle                 (any other command runs as given)
EOF
}

# The one address Fast DDS may use: the container's on the swarm network, which is the one in SWARM_SUBNET
# when set (a Swarm mode task has other networks too, in no fixed order), else eth0's.
address() {
  if [ -n "${SWARM_SUBNET:-}" ]; then
    ip -4 -o addr show to "$SWARM_SUBNET" 2>/dev/null | awk '{ split($4, a, "/"); print a[1]; exit }'
  else
    ip -4 -o addr show dev eth0 2>/dev/null | awk '{ split($4, a, "/"); print a[1]; exit }'
  fi
}

# --discovery-server for each HOST:PORT of SWARM_DISCOVERY (separated by commas), the i-th being the server
# of id i. Each name is waited for (SWARM_DISCOVERY_WAIT s): an orchestrator starts services in no order,
# and a name resolves only once its task runs.
discovery_args() {
  [ -n "${SWARM_DISCOVERY:-}" ] || return 0
  number SWARM_DISCOVERY_WAIT "${SWARM_DISCOVERY_WAIT:-120}"
  args=""
  for server in $(echo "$SWARM_DISCOVERY" | tr ',' ' '); do
    host="${server%:*}"
    [ "$host" != "$server" ] || fail "SWARM_DISCOVERY=$SWARM_DISCOVERY: $server is not HOST:PORT"
    waited=0
    until getent hosts "$host" >/dev/null; do
      [ "$waited" -lt "${SWARM_DISCOVERY_WAIT:-120}" ] || fail "SWARM_DISCOVERY: $host did not resolve within ${SWARM_DISCOVERY_WAIT:-120} s"
      sleep 1
      waited=$((waited + 1))
    done
    args="$args --discovery-server $server"
  done
  echo "$args"
}

scenario_file() {
  name="${SWARM_SCENARIO:-circle}"
  if [ -f "$name" ]; then
    echo "$name"
  elif [ -f "$data/scenarios/$name.textproto" ]; then
    echo "$data/scenarios/$name.textproto"
  else
    fail "SWARM_SCENARIO=$name: no such file, and no built-in scenario of that name (built-ins: $(cd "$data/scenarios" && find . -name '*.textproto' | sed 's|^\./||; s|\.textproto$||' | sort | tr '\n' ' '))"
  fi
}

number() {  # number NAME VALUE: VALUE must be a whole number
  case "$2" in
    '' | *[!0-9]*) fail "$1=$2: must be a whole number" ;;
  esac
}

own_address() {
  ip="$(address)"
  where="on eth0"
  [ -z "${SWARM_SUBNET:-}" ] || where="in SWARM_SUBNET=$SWARM_SUBNET"
  [ -n "$ip" ] || fail "no IPv4 address $where: is the container on the swarm network?"
  echo "$ip"
}

# SWARM_RUN_ID, the same in every container of the swarm: only that run's world is believed (docs/dds.md,
# "Run identity"); unset, the first participant to speak for the world is.
run_id_args() {
  [ -n "${SWARM_RUN_ID:-}" ] || return 0
  case "$SWARM_RUN_ID" in
    *[!A-Za-z0-9._:-]*) fail "SWARM_RUN_ID=$SWARM_RUN_ID: a run id is 1 to 100 letters, digits and . _ : -" ;;
  esac
  echo "--run-id $SWARM_RUN_ID"
}

network_args() {
  ip="$(own_address)"
  number SWARM_DOMAIN "${SWARM_DOMAIN:-0}"
  run_id="$(run_id_args)"
  echo "--transport udp --interface $ip --domain ${SWARM_DOMAIN:-0} --max-seconds ${SWARM_MAX_SECONDS:-3600} $run_id"
}

# The kernel impairment flags from SWARM_KERNEL_LOSS / _DELAY / _JITTER (e.g. 20%, 100ms, 10ms).
kernel_args() {
  args=""
  [ -z "${SWARM_KERNEL_LOSS:-}" ] || args="$args --kernel-loss $SWARM_KERNEL_LOSS"
  [ -z "${SWARM_KERNEL_DELAY:-}" ] || args="$args --kernel-delay $SWARM_KERNEL_DELAY"
  [ -z "${SWARM_KERNEL_JITTER:-}" ] || args="$args --kernel-jitter $SWARM_KERNEL_JITTER"
  echo "$args"
}

# DDS Security when SWARM_KEYS has put this kind of process's keys on /keys (`swarm keys` makes them);
# nothing when /keys is the empty docker/no-keys.
security_args() {  # security_args IDENTITY
  [ -f /keys/ca.pem ] || return 0
  [ -f "/keys/$1.pem" ] || fail "SWARM_KEYS: /keys holds no certificate for '$1' (make the keys with: swarm keys DIR --domain D)"
  echo "--security-dir /keys --security-identity $1"
}

# SWARM_ROBOTS_PER_AGENT robots in each agent container's one process (docs/design-shared-processes.md),
# their ids from the world in the order they join: SWARM_AGENTS containers make SWARM_AGENTS times this
# robots.
robots_per_agent() {
  number SWARM_ROBOTS_PER_AGENT "${SWARM_ROBOTS_PER_AGENT:-1}"
  [ "${SWARM_ROBOTS_PER_AGENT:-1}" -ge 1 ] && [ "${SWARM_ROBOTS_PER_AGENT:-1}" -le 1000 ] ||
    fail "SWARM_ROBOTS_PER_AGENT=$SWARM_ROBOTS_PER_AGENT: an agent container hosts 1 to 1000 robots"
}

run() {
  echo "entrypoint: $role: $*"
  exec "$@"
}

# Each check runs on its own line: a failure inside a $(...) used as an argument would not stop us.
case "$role" in
  world | monitor | agent)
    net="$(network_args)"
    security="$(security_args "$role")"
    servers="$(discovery_args)"
    net="$net $servers $security"
    ;;
esac
case "$role" in
  world)
    scenario="$(scenario_file)"
    # Unset: as many agents as join (`--scale agent=N`), the run starting once none has for a while.
    if [ -n "${SWARM_AGENTS:-}" ]; then
      number SWARM_AGENTS "$SWARM_AGENTS"
      robots_per_agent
      # Creating containers is slow (40 took 38 s here): wait longer than the world's 60 s default.
      number SWARM_JOIN_TIMEOUT "${SWARM_JOIN_TIMEOUT:-180}"
      # The monitor is a service of the same stack: tick 0 waits until it hears every robot.
      args="--agents $((SWARM_AGENTS * ${SWARM_ROBOTS_PER_AGENT:-1})) --join-timeout ${SWARM_JOIN_TIMEOUT:-180} --await-monitor"
    else
      number SWARM_JOIN_SETTLE "${SWARM_JOIN_SETTLE:-5}"
      args="--join-settle ${SWARM_JOIN_SETTLE:-5}"
    fi
    if [ -n "${SWARM_SEED:-}" ]; then number SWARM_SEED "$SWARM_SEED"; args="$args --seed $SWARM_SEED"; fi
    if [ -n "${SWARM_MAX_TICKS:-}" ]; then number SWARM_MAX_TICKS "$SWARM_MAX_TICKS"; args="$args --max-ticks $SWARM_MAX_TICKS"; fi
    [ -z "${SWARM_LOSS:-}" ] || args="$args --loss $SWARM_LOSS"
    [ -z "${SWARM_LATENCY:-}" ] || args="$args --latency $SWARM_LATENCY"
    [ -z "${SWARM_JITTER:-}" ] || args="$args --jitter $SWARM_JITTER"
    # shellcheck disable=SC2086  # word splitting of the built argument lists is intended
    run swarm-world "$scenario" $net $args
    ;;
  monitor)
    scenario="$(scenario_file)"
    name="$(basename "$scenario" .textproto)"
    out="/runs/${SWARM_RUN:-$name-$(date -u +%Y%m%d-%H%M%S)}"
    # shellcheck disable=SC2086
    run swarm-monitor $net --out "$out" --web 8080 --web-address 0.0.0.0 $(kernel_args)
    ;;
  agent)
    robots_per_agent
    net="$net --robots ${SWARM_ROBOTS_PER_AGENT:-1}"
    # The node (host) the record names the robots' by; the agent refuses a name that is not one word.
    [ -z "${SWARM_NODE:-}" ] || net="$net --node $SWARM_NODE"
    kernel="$(kernel_args)"
    # Secured, a handshake Fast DDS 2.9.1 lost is made good by joining again (docs/security.md).
    [ -z "$security" ] || net="$net --rejoin-after 8"
    if [ -z "$kernel" ]; then
      # shellcheck disable=SC2086
      run swarm-agent $net
    fi
    # The other agents' packets: from SWARM_AGENT_SUBNET where the addresses are planned (compose.yml),
    # else by the DSCP mark every agent sets (stack.yml: the orchestrator hands out the addresses).
    from="--from-marked"
    [ -z "${SWARM_AGENT_SUBNET:-}" ] || from="--from $SWARM_AGENT_SUBNET"
    seed="$(hostname | cksum | cut -d' ' -f1)"
    # shellcheck disable=SC2086
    run swarm impair $kernel $from --seed "$seed" -- swarm-agent $net
    ;;
  discovery)
    # A Fast DDS Discovery Server: SWARM_DISCOVERY_ID is its place in the agents' SWARM_DISCOVERY list.
    ip="$(own_address)"
    number SWARM_DISCOVERY_ID "${SWARM_DISCOVERY_ID:-0}"
    number SWARM_DISCOVERY_PORT "${SWARM_DISCOVERY_PORT:-11811}"
    # The profile gives the server 4 MiB socket buffers, as under `swarm run` (docs/dds.md).
    run fast-discovery-server -i "${SWARM_DISCOVERY_ID:-0}" -l "$ip" -p "${SWARM_DISCOVERY_PORT:-11811}" \
      -x "swarm.discovery_server@$data/common/dds/swarm_qos.xml"
    ;;
  help | --help | -h)
    usage
    ;;
  *)
    exec "$@"
    ;;
esac
