#!/usr/bin/env bash
# A short distributed run (world, monitor and 6 agents over UDP) with the binaries of this build: it must
# end with status 0, and no process may report a sanitizer finding. In a sanitizer build that puts every
# process, and the Fast DDS threads calling into our code, under the sanitizer.
#   tests/sanitizers/distributed_run.sh PATH/TO/swarm
set -uo pipefail
swarm="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$swarm" run circle --agents 6 --transport udp --max-ticks 60 --out "$work/run" --quiet --max-seconds 150 \
  > "$work/out" 2>&1
status=$?
findings="$(grep -l -E "ERROR: (Address|Leak)Sanitizer|WARNING: ThreadSanitizer|runtime error:" \
  "$work/out" "$work"/run/logs/*.log 2>/dev/null)"
if [ -n "$findings" ]; then
  for f in $findings; do echo "== $f"; grep -A30 -E "Sanitizer|runtime error:" "$f" | head -60; done
  echo "FAIL: sanitizer findings in a distributed run"
  exit 1
fi
if [ "$status" -ne 0 ]; then
  cat "$work/out"
  echo "FAIL: swarm run ended with status $status"
  exit 1
fi
echo "a distributed run of 6 agents ended 0 with no sanitizer finding"
