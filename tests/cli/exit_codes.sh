#!/usr/bin/env bash
# The `swarm` binary as a user meets it: exit status and the first words of each message.
# Usage: exit_codes.sh PATH_TO_SWARM SOURCE_DIR
set -u
swarm="$1"
src="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
passed=0
failed=0

expect() {  # expect CODE PATTERN -- ARGS...
  local code="$1" pattern="$2"
  shift 3
  local out status
  out="$("$swarm" "$@" 2>&1)"
  status=$?
  if [ "$status" -eq "$code" ] && grep -qE -- "$pattern" <<<"$out"; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    echo "FAIL: swarm $* -> exit $status (want $code), output:"
    echo "$out" | head -5
  fi
}

expect_daemon() {  # expect_daemon PROGRAM CODE PATTERN -- ARGS...: the same, of a program beside swarm
  local saved="$swarm"
  swarm="$(dirname "$saved")/$1"
  shift
  expect "$@"
  swarm="$saved"
}

printf 'agents: 3\nmap: "%s/maps/circle.pgm"\ndvf { speed: -0.5 }\n' "$src" >"$work/neg.textproto"
printf 'agents: 3\nmap: "%s/maps/circle.pgm"\nbogus: 1\n' "$src" >"$work/unknown.textproto"
printf 'agents: 3\nmap: "%s/maps"\n' "$src" >"$work/dirmap.textproto"
printf 'agents: 5000\nmap: "%s/maps/circle.pgm"\n' "$src" >"$work/many.textproto"
mkfifo "$work/fifo.pgm"

expect 0 "converged at tick|not converged" -- sim circle --agents 5 --max-ticks 50
expect 0 "wrote $work/run" -- sim circle --agents 5 --max-ticks 50 --out "$work/run"
expect 2 "neg.textproto:3:[0-9]+: dvf.speed = -0.5 is not allowed" -- sim "$work/neg.textproto"
expect 2 "unknown.textproto:3:[0-9]+: .*bogus" -- sim "$work/unknown.textproto"
expect 2 "nope.textproto: cannot open the scenario file" -- sim "$work/nope.textproto"
expect 2 "--agents" -- sim circle --agents 0
expect 2 "--sample-every" -- sim circle --sample-every 0
expect 2 "--threads" -- sim circle --threads 300
expect 0 "every 5 ticks and the last" -- sim circle --agents 5 --max-ticks 50 --threads 2 --sample-every 5 --out "$work/sampled"
expect 2 "--controller: ants not in \{dvf,vfa,oavfa,kmeans-dcc,baps,disperse\}" -- sim circle --controller ants
expect 2 "--controller: ants not in" -- run circle --agents 3 --controller ants
expect 0 "converged at tick|not converged" -- sim circle --agents 5 --max-ticks 50 --controller kmeans-dcc
expect 2 "--problem: 3 not in" -- bench baselines --problem 3
expect 0 "12 robots \(disperse\)" -- sim paper/p10 --agents 12 --max-ticks 100 --controller disperse
expect 2 "nothing.pgm: cannot open the map file" -- sim circle --map "$work/nothing.pgm"
expect 2 "subcommand" --
expect 2 "maps: the map file is a directory" -- sim "$work/dirmap.textproto"
expect 2 "fifo.pgm: the map file is not a regular file" -- sim circle --map "$work/fifo.pgm"
expect 2 ": the scenario file is a directory" -- sim "$work"
expect 2 "agents: 5000 robots need 5000 agent processes, more than the 1000" -- run "$work/many.textproto"
expect 2 "--robots-per-process: Value 0 not in range" -- run circle --robots-per-process 0
expect 2 "20x: not a probability" -- sim circle --loss 20x
expect 2 "150%: a probability must be in 0..100%" -- sim circle --loss 150%
expect 2 "-5ms: a duration must be >= 0" -- sim circle --latency -5ms
expect 0 "converged at tick|not converged" -- sim circle --agents 5 --max-ticks 50 --loss 20% --latency 100ms --jitter 20ms
expect 2 "nope.textproto: cannot open the scenario file" -- bench loss "$work/nope.textproto" --reps 1
expect 0 "wrote $work/results" -- bench loss circle --reps 1 --results "$work/results"
expect 2 "nope.textproto: cannot open the scenario file" -- run "$work/nope.textproto"
expect 2 "needs --transport udp" -- run circle --discovery-server --transport shm
expect 2 "neg.textproto:3:[0-9]+: dvf.speed = -0.5 is not allowed" -- run "$work/neg.textproto"
expect 2 "--kernel-loss requires --netns" -- run circle --kernel-loss 20%
expect 2 "--join-timeout: -3 is not a number from 1 to 3600" -- run circle --join-timeout -3
# Numbers that are not: nan passes every comparison, so these once started a run that then failed.
expect 2 "--max-seconds: nan is not a finite number above 0" -- run circle --max-seconds nan --out "$work/nan"
expect 2 "--join-timeout: nan is not a number from 1 to 3600" -- run circle --join-timeout nan --out "$work/nan"
expect 2 "--r-cov: inf is not a finite number above 0" -- sim circle --r-cov inf
expect 2 "nan: not a number" -- sim circle --loss nan
expect 2 "inf: not a number" -- impair --kernel-delay inf --from 10.0.0.0/8 -- true
expect 2 "--seed: -1 is not a whole number from 0 to 18446744073709551615" -- sim circle --seed -1
expect 2 "--seed: 18446744073709551616 is not a whole number" -- run circle --seed 18446744073709551616
expect 2 "--transport: foo is not a transport \(shm or udp\)" -- run circle --transport foo
expect 2 "--netns needs --transport udp" -- run circle --netns --transport shm
expect 2 "30x: not a probability" -- run circle --netns --kernel-loss 30x
expect 2 "--netns does not work with --discovery-server" -- run circle --netns --discovery-server
expect 2 "--secure runs over UDP" -- run circle --secure --transport shm
expect 2 "--secure runs with simple discovery only" -- run circle --secure --discovery-server
expect 2 "--keep-keys requires --secure" -- run circle --keep-keys
expect 0 "world/, monitor/, agent/ \(agent and agent-0 .. agent-1\)" -- keys "$work/keys" --domain 9 --agents 2
expect 2 "holds keys already" -- keys "$work/keys" --domain 9
expect 2 "--domain" -- keys "$work/other-keys" --domain 500
expect 0 "wrote $work/noise" -- bench noise --reps 1 --distributed-reps 0 --results "$work/noise"
expect 0 "wrote $work/pics/" -- replay "$work/run" --png --out "$work/pics"
expect 2 "summary.json: cannot open it" -- replay "$work/nothing"
expect 0 "Usage" -- sim --help
expect 2 "give the command to run after" -- impair --kernel-loss 20% --from 10.0.0.0/8 --
expect 2 "--from '10.0.0' is not an IPv4 subnet" -- impair --kernel-loss 20% --from 10.0.0 -- true
expect 2 "nosuch-program: no such program on PATH" -- impair --kernel-loss 20% --from 10.0.0.0/8 -- nosuch-program
expect 2 "20x: not a probability" -- impair --kernel-loss 20x --from 10.0.0.0/8 -- true
expect 3 "" -- impair --from 10.0.0.0/8 -- sh -c "exit 3"
expect 2 "--from|source" -- impair --kernel-loss 20% -- true
expect 2 "--from|source" -- impair --kernel-loss 20% --from 10.0.0.0/8 --from-marked -- true
expect 2 "give a subnet" -- impair --kernel-loss 20% --from "" -- true
# Every program ends a refused flag with 2, not CLI11's own codes, and --help with 0 (README, "Exit status").
for daemon in swarm-world swarm-agent swarm-monitor swarm-netdelay; do
  expect_daemon "$daemon" 2 "bogus|is required" -- --bogus
  expect_daemon "$daemon" 0 "Usage" -- --help
  expect_daemon "$daemon" 2 "--max-seconds: nan is not a finite number above 0" -- --max-seconds nan
done
# A discovery server given badly is bad input; one whose name does not resolve fails at the start, named.
expect_daemon swarm-agent 2 "discovery server \"discovery-0\" is not allowed: give HOST:PORT" -- \
  --transport udp --discovery-server discovery-0
expect_daemon swarm-agent 1 "discovery server \"nowhere.invalid:11811\": cannot resolve nowhere.invalid" -- \
  --transport udp --discovery-server 127.0.0.1:11811 --discovery-server nowhere.invalid:11811 --max-seconds 5

for refused in neg nan; do
  [ -e "$work/$refused" ] && { echo "FAIL: a rejected run left $refused behind"; failed=$((failed + 1)); }
done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
