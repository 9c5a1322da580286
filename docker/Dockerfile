# The swarm-dvf runtime image: swarm-world, swarm-monitor, swarm-agent, swarm-netdelay, the `swarm` CLI and
# Fast DDS's discovery server, with the built-in scenarios, maps, QoS profiles and dashboard page. One image
# serves every service of docker/compose.yml and docker/stack.yml; docker/entrypoint.sh picks the role.
#
#   docker build -f docker/Dockerfile -t swarm-dvf .        (from the repository root)
#
# Without a registry, docker/base-image.sh makes debian:bookworm-slim from Debian's packages first.
ARG BASE_IMAGE=debian:bookworm-slim

FROM ${BASE_IMAGE} AS build
# The same package list as a developer machine's build (scripts/setup.sh --build), as its own layer so
# that source changes do not reinstall it.
# fastddsgen's Java fails to configure on slim images without the man folder update-alternatives links into.
COPY scripts/setup.sh /tmp/setup.sh
RUN mkdir -p /usr/share/man/man1 && bash /tmp/setup.sh --build && rm -rf /var/lib/apt/lists/*
# Debian's fast-discovery-server, for docker/stack.yml's discovery services: only its binary goes on (it
# loads libfastrtps, which the programs load too; its package would bring Python for the fastdds wrapper).
RUN apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends fastdds-tools \
    && rm -rf /var/lib/apt/lists/*
# The programs find scenarios, maps, QoS and web files by the paths they were built in: build where the
# runtime stage puts them. The context is only what the build reads and the entrypoint (.dockerignore), so
# that a change to tests or docs keeps the cache; one COPY, since each layer costs seconds to commit.
COPY . /opt/swarm-dvf/
RUN cmake -S /opt/swarm-dvf -B /tmp/build -G Ninja -DCMAKE_BUILD_TYPE=Release \
        -DSWARM_BUILD_TESTS=OFF -DSWARM_BUILD_BENCH=OFF >/tmp/configure.log \
    && cmake --build /tmp/build -j2 --target swarm swarm-world swarm-agent swarm-monitor swarm-netdelay \
    && mkdir -p /opt/swarm-dvf/bin \
    && cp /tmp/build/bin/swarm /tmp/build/bin/swarm-world /tmp/build/bin/swarm-agent \
          /tmp/build/bin/swarm-monitor /tmp/build/bin/swarm-netdelay /opt/swarm-dvf/bin/
# The runtime stage installs exactly the Debian packages that own the shared libraries the programs load.
RUN ldd /opt/swarm-dvf/bin/* | awk '$2 == "=>" && $3 ~ /^\// { print $3 }' | sort -u \
      | while read -r lib; do \
          dpkg -S "*/$(basename "$lib")" | cut -d: -f1 | head -n1 || { echo "no package owns $lib" >&2; exit 1; }; \
        done | sort -u > /opt/swarm-dvf/runtime-packages \
    && cat /opt/swarm-dvf/runtime-packages

FROM ${BASE_IMAGE}
COPY --from=build /opt/swarm-dvf/runtime-packages /opt/swarm-dvf/runtime-packages
# iproute2 for the entrypoint's address, iptables for the agents' kernel-level impairment.
RUN apt-get update \
    && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
         $(cat /opt/swarm-dvf/runtime-packages) iproute2 iptables \
    && rm -rf /var/lib/apt/lists/*
COPY --from=build /opt/swarm-dvf/bin /opt/swarm-dvf/bin
COPY --from=build /usr/bin/fast-discovery-server /opt/swarm-dvf/bin/fast-discovery-server
COPY --from=build /opt/swarm-dvf/scenarios /opt/swarm-dvf/scenarios
COPY --from=build /opt/swarm-dvf/maps /opt/swarm-dvf/maps
COPY --from=build /opt/swarm-dvf/web /opt/swarm-dvf/web
COPY --from=build /opt/swarm-dvf/common/dds/swarm_qos.xml /opt/swarm-dvf/common/dds/swarm_qos.xml
COPY --from=build /opt/swarm-dvf/docker/entrypoint.sh /opt/swarm-dvf/bin/entrypoint.sh
ENV PATH=/opt/swarm-dvf/bin:$PATH
VOLUME /runs
ENTRYPOINT ["/opt/swarm-dvf/bin/entrypoint.sh"]
CMD ["help"]
