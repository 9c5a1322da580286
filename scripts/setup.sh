#!/usr/bin/env bash
# Installs every Debian package that the build, the tests and later work need.
# Safe to run again: it only calls apt-get when a package is missing.
#   --quiet   say nothing when nothing is missing
#   --build   only what building the programs needs (docker/Dockerfile's build stage)
set -euo pipefail
quiet=0
build_only=0
for arg in "$@"; do
  case "$arg" in
    --quiet) quiet=1 ;;
    --build) build_only=1 ;;
    *) echo "usage: $0 [--quiet] [--build]" >&2; exit 2 ;;
  esac
done

packages=(
  cmake g++ make ninja-build pkg-config
  libeigen3-dev
  libprotobuf-dev protobuf-compiler
  libspdlog-dev libfmt-dev
  libcli11-dev
  libfastrtps-dev libfastcdr-dev fastddsgen
  libssl-dev libfoonathan-memory-dev libtinyxml2-dev
  libnetfilter-queue-dev
  libcpp-httplib-dev libcairo2-dev libdeflate-dev
)
if [ $build_only -eq 0 ]; then
  packages+=(
    git
    googletest libgtest-dev libgmock-dev
    fastdds-tools
    cyclonedds-dev cyclonedds-tools
    clang-14 libclang-rt-14-dev
    iproute2 iptables nftables
    python3 clang-format clang-tidy
    chromium
    debootstrap
  )
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  [ $quiet -eq 1 ] || echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi
if [ "$(id -u)" -ne 0 ] && ! command -v sudo >/dev/null; then
  echo "setup: missing Debian packages: ${missing[*]}" >&2
  echo "setup: run this script as root to install them" >&2
  exit 1
fi
echo "setup: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q >&2
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}" >&2
