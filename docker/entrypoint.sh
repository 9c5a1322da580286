#!/bin/sh
# Entrypoint of the swarm-dvf image. `world`, `monitor` and `agent` start that process of a container
# swarm (docker/compose.yml) over UDP on the container's eth0, configured by environment variables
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
swarm-dvf image: docker run IMAGE world|monitor|agent   (normally through docker/compose.yml)
                 docker run IMAGE swarm sim circle       (any other command runs as given)
EOF
}

# The one address Fast DDS may use: the container's on the swarm network.
address() {
  ip -4 -o addr show dev eth0 2>/dev/null | awk '{ split($4, a, "/"); print a[1]; exit }'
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

network_args() {
  ip="$(address)"
  [ -n "$ip" ] || fail "no IPv4 address on eth0: is the container on the swarm network?"
  number SWARM_DOMAIN "${SWARM_DOMAIN:-0}"
  echo "--transport udp --interface $ip --domain ${SWARM_DOMAIN:-0} --max-seconds ${SWARM_MAX_SECONDS:-3600}"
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

run() {
  echo "entrypoint: $role: $*"
  exec "$@"
}

# Each check runs on its own line: a failure inside a $(...) used as an argument would not stop us.
case "$role" in
  world | monitor | agent)
    net="$(network_args)"
    security="$(security_args "$role")"
    net="$net $security"
    ;;
esac
case "$role" in
  world)
    scenario="$(scenario_file)"
    # Unset: as many agents as join (`--scale agent=N`), the run starting once none has for a while.
    if [ -n "${SWARM_AGENTS:-}" ]; then
      number SWARM_AGENTS "$SWARM_AGENTS"
      # Creating containers is slow (40 took 38 s here): wait longer than the world's 60 s default.
      number SWARM_JOIN_TIMEOUT "${SWARM_JOIN_TIMEOUT:-180}"
      args="--agents $SWARM_AGENTS --join-timeout ${SWARM_JOIN_TIMEOUT:-180}"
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
    kernel="$(kernel_args)"
    # Secured, a handshake Fast DDS 2.9.1 lost is made good by joining again (docs/security.md).
    [ -z "$security" ] || net="$net --rejoin-after 8"
    if [ -z "$kernel" ]; then
      # shellcheck disable=SC2086
      run swarm-agent $net
    fi
    [ -n "${SWARM_AGENT_SUBNET:-}" ] || fail "SWARM_KERNEL_* needs SWARM_AGENT_SUBNET (the agents' addresses, CIDR)"
    seed="$(hostname | cksum | cut -d' ' -f1)"
    # shellcheck disable=SC2086
    run swarm impair $kernel --from "$SWARM_AGENT_SUBNET" --seed "$seed" -- swarm-agent $net
    ;;
  help | --help | -h)
    usage
    ;;
  *)
    exec "$@"
    ;;
esac
