# The swarm as a Docker Swarm mode stack: two Fast DDS Discovery Servers, one world, one monitor and
# SWARM_AGENTS agent tasks of one replicated service, on an overlay network, from the image compose.yml
# builds. After `docker swarm init` (one machine) or on a multi-node swarm, from the repository root:
#
#   docker stack deploy --resolve-image never -c docker/stack.yml swarm-dvf
#
# docker/README.md ("Swarm mode") has how to collect the record, the variables, and how the image reaches
# nodes that did not build it; docs/orchestrators.md why it is laid out so.
#
# Overlay networks carry no multicast, so discovery goes through the servers, which the processes find by
# service name (DNS). Each process lists both servers: either alone keeps the swarm discovering (Fast DDS
# server redundancy: the servers are not linked to each other, every client registers with each).
# Swarm mode gives addresses itself, so an agent tells the other agents' packets by the DSCP mark each
# agent sets (`swarm impair --from-marked`), not by a subnet as compose.yml does.
version: "3.9"

x-swarm-service: &swarm-service
  image: swarm-dvf:${SWARM_IMAGE_TAG:-latest}
  networks: [swarm]

x-swarm-environment: &swarm-environment
  SWARM_SCENARIO: ${SWARM_SCENARIO:-circle}
  SWARM_AGENTS: ${SWARM_AGENTS:-20}
  # Robots in each agent task's one process: the run has SWARM_AGENTS x SWARM_ROBOTS_PER_AGENT robots.
  SWARM_ROBOTS_PER_AGENT: ${SWARM_ROBOTS_PER_AGENT:-1}
  SWARM_JOIN_TIMEOUT: ${SWARM_JOIN_TIMEOUT:-300}
  SWARM_DOMAIN: ${SWARM_DOMAIN:-0}
  SWARM_RUN_ID: ${SWARM_RUN_ID:-}
  SWARM_SEED: ${SWARM_SEED:-}
  SWARM_MAX_TICKS: ${SWARM_MAX_TICKS:-}
  SWARM_MAX_SECONDS: ${SWARM_MAX_SECONDS:-3600}
  SWARM_KERNEL_LOSS: ${SWARM_KERNEL_LOSS:-}
  SWARM_KERNEL_DELAY: ${SWARM_KERNEL_DELAY:-}
  SWARM_KERNEL_JITTER: ${SWARM_KERNEL_JITTER:-}
  # Which of a task's addresses is on the swarm network (it has others, in no fixed order).
  SWARM_SUBNET: ${SWARM_NET:-10.78}.0.0/16
  SWARM_DISCOVERY: discovery-0:11811,discovery-1:11811
  SWARM_DISCOVERY_WAIT: ${SWARM_DISCOVERY_WAIT:-120}

# The processes of a run end with it: none is restarted (a killed agent is a lost robot, as in compose.yml).
x-run-once: &run-once
  restart_policy:
    condition: none

x-discovery: &discovery
  <<: *swarm-service
  command: discovery
  # fast-discovery-server ends on SIGINT (SIGTERM to a PID 1 without a handler does nothing).
  stop_signal: SIGINT
  deploy: &discovery-deploy
    # Servers are kept up: a server that fails comes back (at a new address, which clients that
    # resolved the old one do not learn: the other server carries them).
    restart_policy:
      condition: on-failure
    # Dnsrr: the name resolves to the task's own address, which the server announces, not to a virtual IP.
    endpoint_mode: dnsrr

services:
  # The two servers on different nodes where there are workers (SWARM_DISCOVERY_1_ROLE=worker): a node that
  # fails takes one of them at most. On one node both are on it.
  discovery-0:
    <<: *discovery
    environment:
      <<: *swarm-environment
      SWARM_DISCOVERY_ID: 0
    deploy:
      <<: *discovery-deploy
      placement:
        constraints: [node.role == manager]

  discovery-1:
    <<: *discovery
    environment:
      <<: *swarm-environment
      SWARM_DISCOVERY_ID: 1
    deploy:
      <<: *discovery-deploy
      placement:
        constraints:
          - "node.role == ${SWARM_DISCOVERY_1_ROLE:-manager}"

  world:
    <<: *swarm-service
    command: world
    environment:
      <<: *swarm-environment
      SWARM_LOSS: ${SWARM_LOSS:-}
      SWARM_LATENCY: ${SWARM_LATENCY:-}
      SWARM_JITTER: ${SWARM_JITTER:-}
    deploy:
      <<: *run-once
      endpoint_mode: dnsrr

  monitor:
    <<: *swarm-service
    command: monitor
    environment:
      <<: *swarm-environment
      SWARM_RUN: ${SWARM_RUN:-}
    volumes:
      - runs:/runs
    # The dashboard on the monitor's node (host mode: the routing mesh would need a virtual IP).
    ports:
      - target: 8080
        published: ${SWARM_WEB_PORT:-8080}
        protocol: tcp
        mode: host
    deploy:
      <<: *run-once
      # On a manager, where the record is collected (docker/README.md).
      placement:
        constraints: [node.role == manager]

  agent:
    <<: *swarm-service
    command: agent
    environment:
      <<: *swarm-environment
      # The node the task runs on, for the record's delivery between nodes (a template Swarm mode fills in).
      SWARM_NODE: "{{.Node.Hostname}}"
    # For SWARM_KERNEL_*: iptables and NFQUEUE in the task's own network namespace (Engine 20.10 or later).
    cap_add: [NET_ADMIN]
    deploy:
      <<: *run-once
      replicas: ${SWARM_AGENTS:-20}
      endpoint_mode: dnsrr

networks:
  swarm:
    driver: overlay
    attachable: true
    ipam:
      config:
        - subnet: ${SWARM_NET:-10.78}.0.0/16

volumes:
  runs:
