# A container swarm: one world, one monitor and SWARM_AGENTS agent containers on one bridge network,
# Fast DDS over UDP. From the repository root (docker/README.md has the details):
#
#   docker-compose -f docker/compose.yml up --scale agent=20 --exit-code-from monitor
#
# (or `docker compose` where Compose v2 is installed). The monitor writes its run directory to the
# `runs` volume and serves the dashboard on http://127.0.0.1:${SWARM_WEB_PORT:-8080}/.
# DDS Security: `swarm keys DIR --domain D`, then SWARM_KEYS=DIR SWARM_DOMAIN=D (each container gets only
# its own kind's keys, read-only; unset, the empty docker/no-keys: not secured).
# The Compose Specification, with no `version` key: Debian's docker-compose 1.29 reads it (as 3.9), and so
# does Compose v2 and later, which warns about a version key. Both honour ip_range and scale.

x-swarm-service: &swarm-service
  image: swarm-dvf:${SWARM_IMAGE_TAG:-latest}
  build:
    context: ..
    dockerfile: docker/Dockerfile
  environment: &swarm-environment
    SWARM_SCENARIO: ${SWARM_SCENARIO:-circle}
    # Set: the world waits for exactly this many agents (and `scale` below starts them). Unset: the run
    # has as many as join, so `--scale agent=N` alone sizes it; it starts SWARM_JOIN_SETTLE s after the
    # last join.
    SWARM_AGENTS: ${SWARM_AGENTS:-}
    # Robots in each agent container's one process: SWARM_AGENTS (or --scale) containers of this many
    # robots each.
    SWARM_ROBOTS_PER_AGENT: ${SWARM_ROBOTS_PER_AGENT:-1}
    SWARM_JOIN_SETTLE: ${SWARM_JOIN_SETTLE:-5}
    SWARM_JOIN_TIMEOUT: ${SWARM_JOIN_TIMEOUT:-180}
    SWARM_DOMAIN: ${SWARM_DOMAIN:-0}
    # The same run id for every container: only this run's world is believed (docs/dds.md, "Run identity").
    SWARM_RUN_ID: ${SWARM_RUN_ID:-}
    SWARM_SEED: ${SWARM_SEED:-}
    SWARM_MAX_TICKS: ${SWARM_MAX_TICKS:-}
    SWARM_MAX_SECONDS: ${SWARM_MAX_SECONDS:-3600}
    # Kernel-level impairment between agent containers, applied inside each agent (NET_ADMIN) and
    # recorded by the monitor: e.g. 20%, 100ms, 10ms.
    SWARM_KERNEL_LOSS: ${SWARM_KERNEL_LOSS:-}
    SWARM_KERNEL_DELAY: ${SWARM_KERNEL_DELAY:-}
    SWARM_KERNEL_JITTER: ${SWARM_KERNEL_JITTER:-}
    SWARM_AGENT_SUBNET: ${SWARM_NET:-172.28}.128.0/17
    # Every container runs on this one engine: the record names one node (not each container's host name).
    SWARM_NODE: ${SWARM_NODE:-compose-host}
  restart: "no"

services:
  world:
    <<: *swarm-service
    command: world
    environment:
      <<: *swarm-environment
      # The simulated link model on top of the real network (the world hands it to every agent).
      SWARM_LOSS: ${SWARM_LOSS:-}
      SWARM_LATENCY: ${SWARM_LATENCY:-}
      SWARM_JITTER: ${SWARM_JITTER:-}
    networks:
      swarm:
        ipv4_address: ${SWARM_NET:-172.28}.0.2
    volumes:
      - ${SWARM_KEYS:-./no-keys}/world:/keys:ro

  monitor:
    <<: *swarm-service
    command: monitor
    environment:
      <<: *swarm-environment
      SWARM_RUN: ${SWARM_RUN:-}
    depends_on: [world]
    networks:
      swarm:
        ipv4_address: ${SWARM_NET:-172.28}.0.3
    ports:
      - "127.0.0.1:${SWARM_WEB_PORT:-8080}:8080"
    volumes:
      - runs:/runs
      - ${SWARM_KEYS:-./no-keys}/monitor:/keys:ro

  agent:
    <<: *swarm-service
    command: agent
    depends_on: [world]
    # For SWARM_KERNEL_*: iptables and NFQUEUE in the agent's own network namespace.
    cap_add: [NET_ADMIN]
    scale: ${SWARM_AGENTS:-20}
    networks:
      - swarm
    volumes:
      - ${SWARM_KEYS:-./no-keys}/agent:/keys:ro

# World and monitor have fixed addresses; agents get theirs from the upper half, so "from another
# agent" is one source match (the same plan as `swarm run --netns`).
networks:
  swarm:
    driver: bridge
    ipam:
      config:
        - subnet: ${SWARM_NET:-172.28}.0.0/16
          ip_range: ${SWARM_NET:-172.28}.128.0/17

volumes:
  runs:
