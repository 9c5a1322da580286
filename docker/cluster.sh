#!/usr/bin/env bash
# A Docker Swarm cluster of several nodes on this one machine: each node a Docker engine in a container of its
# own (docker/node.Dockerfile) on a bridge network of the cluster's, the swarm-dvf image loaded into each, node
# 1 the manager and the others workers (docs/orchestrators.md, "A cluster on one machine").
#
#   docker/cluster.sh up [N]    # N nodes, 2 to 9 (default 3); builds the images it needs first
#   docker/cluster.sh status    # each node: container, address, role and state in the swarm, image loaded
#   docker/cluster.sh down      # removes the nodes, the network and the nodes' cgroups; also after a failed up
#   docker/cluster.sh runs STACK DIR  # copies the records of stack STACK's monitor (its runs volume) to DIR
#
# On the nodes: docker/cluster.sh exec N COMMAND... runs COMMAND in node N (e.g. `exec 1 docker node ls`).
# A stack deployed on node 1 (the manager) publishes the dashboard on node 1's address, which the host
# reaches over the cluster's bridge: http://10.74.0.11:8080/ by default.
# Needs root and a Docker engine. The node containers cannot be --privileged here (CAP_SYS_RESOURCE is not
# in this sandbox's bounding set): they get every other capability, no seccomp or AppArmor profile, the
# host's cgroup tree (each node's engine puts its containers under a cgroup parent named after the node)
# and a tmpfs for their images. This kernel has no IPVS: stacks on the cluster use `endpoint_mode: dnsrr`.
# SWARM_CLUSTER_NAME (default swarm-dvf-cluster) and SWARM_CLUSTER_NET (the /24's first three bytes,
# default 10.74.0) let two clusters, or a test's, live side by side.
set -Eeuo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
name="${SWARM_CLUSTER_NAME:-swarm-dvf-cluster}"
net="${SWARM_CLUSTER_NET:-10.74.0}"
node_image="swarm-dvf-node:latest"
image="swarm-dvf:${SWARM_IMAGE_TAG:-latest}"
label="swarm-dvf.cluster=$name"

usage() {
  sed -n '6,10p' "$0" >&2
  exit 2
}
node_name() { echo "$name-node-$1"; }
node_address() { echo "$net.$((10 + $1))"; }
in_node() {
  local n="$1"
  shift
  docker exec "$(node_name "$n")" "$@"
}
# The node containers of this cluster, node 1 first.
node_containers() { docker ps -a --filter "label=$label" --format '{{.Names}}' | sort -V; }

# Everything of the cluster's, whatever state an earlier up left it in.
down() {
  local container cgroup
  for container in $(node_containers); do
    docker rm -f "$container" >/dev/null
  done
  docker network rm "$name" >/dev/null 2>&1 || true
  # Each node's engine made its containers' cgroups under /NODE in every controller; they are empty once the
  # node is gone.
  for cgroup in /sys/fs/cgroup/*/"$name"-node-* /sys/fs/cgroup/"$name"-node-*; do
    [ -d "$cgroup" ] && find "$cgroup" -depth -type d -exec rmdir {} + 2>/dev/null || true
  done
}

# The base image (offline, when missing), the swarm-dvf image and the node image; logs in $1.
build_images() {
  local log="$1"
  if ! docker image inspect debian:bookworm-slim >/dev/null 2>&1; then
    "$root/docker/base-image.sh" >>"$log" 2>&1 || return 1
  fi
  docker build -f "$root/docker/Dockerfile" -t "$image" "$root" >>"$log" 2>&1 &&
    docker build -f "$root/docker/node.Dockerfile" -t "$node_image" "$root/docker" >>"$log" 2>&1
}

# Starts node $1 and waits up to 60 s for its engine to answer.
start_node() {
  local n="$1" until=$(($(date +%s) + 60))
  docker run -d --name "$(node_name "$n")" --hostname "node-$n" --label "$label" \
    --network "$name" --ip "$(node_address "$n")" \
    --cap-add ALL --cap-drop SYS_RESOURCE --security-opt seccomp=unconfined \
    --security-opt apparmor=unconfined --security-opt systempaths=unconfined --device /dev/fuse \
    -v /sys/fs/cgroup:/sys/fs/cgroup:rw --tmpfs /run --tmpfs /var/lib/docker:exec,size=4g \
    "$node_image" --cgroup-parent "/$(node_name "$n")" >/dev/null
  until in_node "$n" docker info >/dev/null 2>&1; do
    if [ "$(date +%s)" -ge "$until" ]; then
      echo "cluster: node $n's engine did not answer within 60 s:" >&2
      docker logs "$(node_name "$n")" 2>&1 | tail -5 >&2
      return 1
    fi
    sleep 0.5
  done
}

# Node 1 makes the swarm, the others join it as workers; waits up to 60 s for all N to be Ready.
form_swarm() {
  local count="$1" n token until=$(($(date +%s) + 60))
  in_node 1 docker swarm init --advertise-addr "$(node_address 1)" >/dev/null
  token="$(in_node 1 docker swarm join-token -q worker)"
  for n in $(seq 2 "$count"); do
    in_node "$n" docker swarm join --advertise-addr "$(node_address "$n")" --token "$token" \
      "$(node_address 1):2377" >/dev/null
  done
  until [ "$(in_node 1 docker node ls --format '{{.Status}}' | grep -c '^Ready$')" -eq "$count" ]; do
    if [ "$(date +%s)" -ge "$until" ]; then
      echo "cluster: not every node was Ready within 60 s:" >&2
      in_node 1 docker node ls >&2
      return 1
    fi
    sleep 0.5
  done
}

up() {
  local count="${1:-3}" n started log
  [[ "$count" =~ ^[2-9]$ ]] || { echo "cluster: up takes 2 to 9 nodes, not $count" >&2; exit 2; }
  docker info >/dev/null 2>&1 || { echo "cluster: no Docker engine answers (docker info failed)" >&2; exit 1; }
  if [ -n "$(node_containers)" ]; then
    echo "cluster: $name is up already (docker/cluster.sh status; docker/cluster.sh down first)" >&2
    exit 1
  fi
  started=$(date +%s)
  log="$(mktemp /tmp/swarm-cluster-build-XXXXXX.log)"
  echo "cluster: building the images (log: $log)"
  build_images "$log" || { tail -20 "$log" >&2; echo "cluster: the images did not build" >&2; exit 1; }
  trap 'echo "cluster: up failed; removing what it made" >&2; down' ERR
  docker network create --subnet "$net.0/24" --label "$label" "$name" >/dev/null
  for n in $(seq 1 "$count"); do
    start_node "$n"
    # The nodes cannot pull: the image goes in as `docker save` wrote it.
    docker save "$image" | docker exec -i "$(node_name "$n")" docker load >/dev/null
  done
  form_swarm "$count"
  trap - ERR
  echo "cluster: $count nodes up in $(($(date +%s) - started)) s, node 1 the manager; $image on each"
  status
}

status() {
  local container n address role swarm state loaded
  if [ -z "$(node_containers)" ]; then
    echo "cluster: $name is not up (docker/cluster.sh up)"
    return 1
  fi
  printf '%-28s %-12s %-9s %-8s %-8s %s\n' node address container role swarm image
  for container in $(node_containers); do
    n="${container##*-}"
    address="$(node_address "$n")"
    state="$(docker inspect -f '{{.State.Status}}' "$container")"
    role=- swarm=- loaded=-
    if [ "$state" = running ]; then
      role="$(in_node "$n" docker info --format '{{if .Swarm.ControlAvailable}}manager{{else}}worker{{end}}' 2>/dev/null || echo -)"
      swarm="$(in_node "$n" docker info --format '{{.Swarm.LocalNodeState}}' 2>/dev/null || echo -)"
      loaded="$(in_node "$n" docker image inspect -f '{{.Id}}' "$image" 2>/dev/null | cut -c8-19 || true)"
    fi
    printf '%-28s %-12s %-9s %-8s %-8s %s\n' "$container" "$address" "$state" "$role" "$swarm" "$loaded"
  done
}

# The monitor's runs volume of stack $1 (on the manager, where stack.yml pins the monitor) copied to $2.
runs() {
  local volume="/var/lib/docker/volumes/${1}_runs/_data"
  in_node 1 test -d "$volume" || { echo "cluster: node 1 has no runs volume of stack $1" >&2; return 1; }
  mkdir -p "$2"
  # Through tar: the node's /var/lib/docker is a tmpfs, which docker cp does not see.
  in_node 1 tar -C "$volume" -cf - . | tar -C "$2" -xf -
}

case "${1:-}" in
  up) shift; up "$@" ;;
  down) down; echo "cluster: $name is down" ;;
  status) status ;;
  exec) [ $# -ge 3 ] || usage; shift; in_node "$@" ;;
  runs) [ $# -eq 3 ] || usage; runs "$2" "$3" ;;
  *) usage ;;
esac
