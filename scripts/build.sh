# Sourced by ./swarm and scripts/test: configure and build quietly, showing the log only on failure.
swarm_build() {
  local root="$1" build="$2"
  shift 2
  local configure=(-G Ninja -DCMAKE_BUILD_TYPE=Release)
  [ -z "${SWARM_SANITIZE:-}" ] || configure+=(-DSWARM_SANITIZE="$SWARM_SANITIZE")
  bash "$root/scripts/setup.sh" --quiet
  mkdir -p "$build"
  local log="$build/build.log"
  if [ ! -f "$build/CMakeCache.txt" ]; then
    echo "swarm: configuring a Release build in $build (the first build takes 3 to 5 minutes on 2 cores)"
    if ! cmake -S "$root" -B "$build" "${configure[@]}" >"$log" 2>&1; then
      cat "$log"; echo "swarm: cmake configure failed (log: $log)"; return 1
    fi
  fi
  if ! cmake --build "$build" -j2 --target "$@" >"$log" 2>&1; then
    cat "$log"; echo "swarm: build failed (log: $log)"; return 1
  fi
}
