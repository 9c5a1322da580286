# The checks of the docker tests (compose_swarm_test.sh, stack_swarm_test.sh). Sourced, not run.

failures=0
check() {  # check DESCRIPTION COMMAND...: a failed check is reported, and the test goes on
  local what="$1"
  shift
  if "$@"; then
    echo "ok: $what"
  else
    echo "FAILED: $what"
    failures=$((failures + 1))
  fi
}

has() { grep -qF -- "$2" <<<"$1"; }  # has TEXT PART

# Checks that the monitor's events.log (of $run, from wait_for_record) reports each robot in victims lost.
check_victims_lost() {
  local id lost
  for id in "${victims[@]}"; do
    lost="$(grep "lost agent=$id " "$run/events.log" || true)"
    check "the monitor reported agent $id lost (${lost:-no such event})" test -n "$lost"
  done
}

# checks_end NAME: "NAME: passed", or how many checks failed and exit status 1.
checks_end() {
  if [ "$failures" -ne 0 ]; then
    echo "$1: $failures checks failed"
    exit 1
  fi
  echo "$1: passed"
}
