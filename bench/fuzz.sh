#!/usr/bin/env bash
# Fuzzes what swarm-dvf reads from files and from the network, with libFuzzer (clang-14 and Debian's
# libclang-rt-14-dev, installed by scripts/setup.sh) under AddressSanitizer and UndefinedBehaviorSanitizer:
#   scenario    scenario text (config::parseScenario), and a few ticks of what it accepts (sim::Simulation)
#   pgm         map files (core::parsePgm)
#   area_tiles  area tiles as CDR bytes off the network, assembled (dds::AreaAssembler)
#   run_record  the files of a run directory (record::parseRunFiles, what swarm replay reads)
# Each target starts from its corpus in tests/fuzz/corpus/TARGET and runs SECONDS; the script prints the
# executions and what was found, per target, with the command. A crash, a leak, a sanitizer finding or an
# input slower than 10 s fails the target; its input is kept in build-fuzz/findings/TARGET/.
#
#   bench/fuzz.sh [--seconds S] [--keep] [TARGET ...]      (default: 60 s, every target)
#   --keep   merge the inputs that found new code into the repository's corpus
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build-fuzz"
seconds=60
keep=0
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) [[ "${2:-}" =~ ^[1-9][0-9]*$ ]] || { echo "fuzz.sh: --seconds takes a whole number" >&2; exit 2; }
               seconds="$2"; shift 2 ;;
    --keep) keep=1; shift ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    scenario|pgm|area_tiles|run_record) targets+=("$1"); shift ;;
    *) echo "fuzz.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
[ ${#targets[@]} -gt 0 ] || targets=(scenario pgm area_tiles run_record)
command -v clang++-14 >/dev/null || { echo "fuzz.sh needs clang++-14: bash scripts/setup.sh" >&2; exit 1; }

bash "$root/scripts/setup.sh" --quiet
log="$build/build.log"
mkdir -p "$build"
if [ ! -f "$build/CMakeCache.txt" ]; then
  echo "fuzz.sh: configuring a clang tree in $build"
  CC=clang-14 CXX=clang++-14 cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DSWARM_FUZZ=ON -DSWARM_BUILD_TESTS=OFF -DSWARM_BUILD_BENCH=OFF \
    -DSWARM_SANITIZE=fuzzer-no-link,address,undefined >"$log" 2>&1 || { cat "$log"; exit 1; }
fi
cmake --build "$build" -j2 --target "${targets[@]/%/_fuzz}" >"$log" 2>&1 || { cat "$log"; exit 1; }

export ASAN_OPTIONS="new_delete_type_mismatch=0"  # Fast DDS 2.9.1's own, at teardown (scripts/test)
export LSAN_OPTIONS="suppressions=$root/tests/sanitizers/lsan.supp:print_suppressions=0"
echo "command: bench/fuzz.sh --seconds $seconds ${targets[*]}"
echo "commit: $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)"
printf '%-11s %12s %10s %8s  %s\n' target executions "exec/s" corpus result
failed=0
for target in "${targets[@]}"; do
  corpus="$root/tests/fuzz/corpus/$target"
  scratch="$build/corpus/$target"
  findings="$build/findings/$target"
  mkdir -p "$scratch" "$findings"
  out="$build/$target.log"
  dictionary=()
  [ -f "$root/tests/fuzz/$target.dict" ] && dictionary=(-dict="$root/tests/fuzz/$target.dict")
  set +e
  # New inputs go to the scratch corpus (the first directory); the repository's is only read.
  "$build/tests/fuzz/${target}_fuzz" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$findings/" "${dictionary[@]}" "$scratch" "$corpus" >"$out" 2>&1
  status=$?
  set -e
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$out" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$out" | tail -1)
  units=$(ls "$scratch" "$corpus" | wc -l)
  if [ $status -eq 0 ]; then
    result="no finding"
  else
    result="FOUND: $(grep -m1 -E 'ERROR:|runtime error|deadly signal|Timeout' "$out" | cut -c1-100); input in $findings (log $out)"
    failed=1
  fi
  printf '%-11s %12s %10s %8s  %s\n' "$target" "${runs:-?}" "${rate:-?}" "$units" "$result"
  if [ $keep -eq 1 ]; then
    "$build/tests/fuzz/${target}_fuzz" -merge=1 "$corpus" "$scratch" >"$build/$target.merge.log" 2>&1
  fi
done
exit $failed
