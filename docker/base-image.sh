#!/usr/bin/env bash
# Builds the Dockerfile's base image, debian:bookworm-slim, from Debian's packages, for Docker engines
# that cannot pull it (no registry reachable). debootstrap makes a minimal bookworm in a scratch folder;
# `docker import` loads it under the name the Dockerfile's FROM lines use, so the same Dockerfile builds
# with a registry or without one.
#
#   docker/base-image.sh            # does nothing when the image is already there
#   docker/base-image.sh --force    # rebuilds it
#
# Needs root (debootstrap chroots) and debootstrap (Debian package `debootstrap`).
# Mirror: $SWARM_DEBIAN_MIRROR, default http://deb.debian.org/debian.
set -euo pipefail

image="debian:bookworm-slim"
mirror="${SWARM_DEBIAN_MIRROR:-http://deb.debian.org/debian}"
force=0
case "${1:-}" in
  "") ;;
  --force) force=1 ;;
  *) echo "usage: $0 [--force]" >&2; exit 2 ;;
esac

if ! docker info >/dev/null 2>&1; then
  echo "base-image: no Docker engine answers (docker info failed)" >&2
  exit 1
fi
if [ $force -eq 0 ] && docker image inspect "$image" >/dev/null 2>&1; then
  echo "base-image: $image is already present (--force rebuilds it)"
  exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "base-image: needs root (debootstrap runs a chroot)" >&2
  exit 1
fi
if ! command -v debootstrap >/dev/null; then
  echo "base-image: needs debootstrap (apt-get install debootstrap; scripts/setup.sh installs it)" >&2
  exit 1
fi

rootfs="$(mktemp -d /tmp/swarm-base-XXXXXX)"
trap 'rm -rf "$rootfs"' EXIT
started=$(date +%s)
echo "base-image: debootstrap bookworm (minbase) from $mirror into $rootfs"
if ! debootstrap --variant=minbase bookworm "$rootfs" "$mirror" >"$rootfs.log" 2>&1; then
  tail -20 "$rootfs.log" >&2
  echo "base-image: debootstrap failed (log: $rootfs.log)" >&2
  exit 1
fi
rm -f "$rootfs.log"

# What the registry's slim image has: the same suites, no package lists, no docs, no caches.
rm -f "$rootfs/etc/apt/sources.list"
cat >"$rootfs/etc/apt/sources.list.d/debian.sources" <<EOF
Types: deb
URIs: $mirror
Suites: bookworm bookworm-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb
URIs: ${mirror%/debian}/debian-security
Suites: bookworm-security
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
EOF
cat >"$rootfs/etc/dpkg/dpkg.cfg.d/docker-slim" <<'EOF'
path-exclude /usr/share/doc/*
path-include /usr/share/doc/*/copyright
path-exclude /usr/share/man/*
path-exclude /usr/share/info/*
path-exclude /usr/share/locale/*
EOF
rm -rf "$rootfs"/var/lib/apt/lists/* "$rootfs"/var/cache/apt/*.bin "$rootfs"/var/cache/apt/archives/*.deb \
  "$rootfs"/var/log/*
# Files only: postinst scripts (update-alternatives) still expect folders such as /usr/share/man/man1.
find "$rootfs/usr/share/man" "$rootfs/usr/share/info" "$rootfs/usr/share/locale" -type f -delete
find "$rootfs/usr/share/doc" -type f ! -name copyright -delete
: >"$rootfs/etc/hostname"

tar -C "$rootfs" --numeric-owner -c . |
  docker import --change 'CMD ["bash"]' --message "debootstrap bookworm minbase ($mirror)" - "$image" >/dev/null
echo "base-image: imported $image ($(docker image inspect -f '{{.Size}}' "$image" | awk '{printf "%.0f MB", $1/1e6}')) in $(($(date +%s) - started)) s"
