#!/usr/bin/env bash
# `swarm impair --from-marked` between two network namespaces on a veth pair: what a process sends under
# it carries the agents' DSCP mark, and a receiver under `--kernel-loss 100% --from-marked` drops every
# marked datagram while unmarked ones (a world's, a monitor's) pass.
# Usage: impair_marked.sh PATH_TO_SWARM. Exits 77 (skipped) without root or network namespaces.
set -euo pipefail
swarm="$1"
[ "$(id -u)" -eq 0 ] || { echo "SKIPPED: needs root"; exit 77; }
command -v python3 >/dev/null || { echo "SKIPPED: needs python3"; exit 77; }
a="swarm-mark-a-$$"
b="swarm-mark-b-$$"
cleanup() { ip netns del "$a" 2>/dev/null || true; ip netns del "$b" 2>/dev/null || true; }
trap cleanup EXIT
ip netns add "$a" && ip netns add "$b" || { echo "SKIPPED: cannot make network namespaces"; exit 77; }
ip -n "$a" link add eth0 type veth peer name eth0 netns "$b"
ip -n "$a" addr add 10.250.0.1/24 dev eth0 && ip -n "$a" link set eth0 up
ip -n "$b" addr add 10.250.0.2/24 dev eth0 && ip -n "$b" link set eth0 up

send() {  # send WORD: 50 datagrams holding WORD to the receiver
  python3 -c 'import socket, sys
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
for _ in range(50):
    s.sendto(sys.argv[1].encode(), ("10.250.0.2", 9999))' "$1"
}
export -f send

counts="$(mktemp)"
ip netns exec "$b" "$swarm" impair --kernel-loss 100% --from-marked -- python3 -c 'import socket, collections
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.bind(("10.250.0.2", 9999))
s.settimeout(4)
heard = collections.Counter()
try:
    while True:
        heard[s.recv(64).decode()] += 1
except socket.timeout:
    pass
print(heard["marked"], heard["plain"])' >"$counts" 2>&1 &
receiver=$!
sleep 1.5
ip netns exec "$a" "$swarm" impair --from-marked -- bash -c 'send marked'
ip netns exec "$a" bash -c 'send plain'
wait "$receiver"
read -r marked plain < <(tail -n1 "$counts")
rm -f "$counts"
echo "received $marked of 50 marked and $plain of 50 plain datagrams"
if [ "$marked" = 0 ] && [ "$plain" = 50 ]; then
  echo "impair --from-marked: passed"
else
  echo "FAILED: want 0 marked and 50 plain"
  exit 1
fi
