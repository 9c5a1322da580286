# A Docker Swarm node as a container: Debian's Docker engine, run by docker/cluster.sh to form a cluster of
# several nodes on one machine (docs/orchestrators.md, "A cluster on one machine"). It holds no swarm-dvf
# program of its own: cluster.sh loads the swarm-dvf image into each node's engine.
#
#   docker build -f docker/node.Dockerfile -t swarm-dvf-node docker/
ARG BASE_IMAGE=debian:bookworm-slim
FROM ${BASE_IMAGE}
RUN apt-get update \
    && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends docker.io iptables iproute2 \
    && rm -rf /var/lib/apt/lists/*
# The node's cgroups go under a parent of its own (cluster.sh passes it), so that the engines of two nodes
# never share one, and cluster.sh down can remove them.
ENTRYPOINT ["dockerd", "--storage-driver", "overlay2", "--host", "unix:///var/run/docker.sock"]
