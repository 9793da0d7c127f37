#!/usr/bin/env bash
# A braking team's view: the package installed to a temporary prefix, examples/braking_consumer built out of
# tree against it alone (find_package(focusdepth CONFIG), CMAKE_PREFIX_PATH = the prefix), and run against the
# demo pipeline started from the installed tree (focusdepth-demo): it prints the depth maps and the brake
# decisions the pipeline publishes, the last decision being the demo's BRAKE.
source "$(dirname "$0")/lib.sh"
# The example is plain Fast DDS with no DDS Security identity of its own: the pipeline runs unsecured for it.
FD_SECURITY=off
fd_init "$@"

PREFIX=$FD_TMP/prefix
cmake --install "$FD_BUILD" --prefix "$PREFIX" >"$FD_TMP/install.log" || fd_fail "cmake --install: $(tail -n 5 "$FD_TMP/install.log")"
# Only the prefix: a copy of the example outside the source tree, configured without any project variable.
cp -r "$FD_SOURCE/examples/braking_consumer" "$FD_TMP/consumer_src"
cmake -S "$FD_TMP/consumer_src" -B "$FD_TMP/consumer_build" -DCMAKE_PREFIX_PATH="$PREFIX" -DCMAKE_BUILD_TYPE=Release \
  >"$FD_TMP/consumer_cmake.log" 2>&1 || fd_fail "configuring the consumer: $(tail -n 20 "$FD_TMP/consumer_cmake.log")"
! grep -q "$FD_SOURCE" "$FD_TMP/consumer_build/CMakeCache.txt" || fd_fail "the consumer's build refers to the source tree"
cmake --build "$FD_TMP/consumer_build" -j 2 >"$FD_TMP/consumer_build.log" 2>&1 ||
  fd_fail "building the consumer: $(grep -m 5 -A 3 error "$FD_TMP/consumer_build.log")"
fd_log "braking_consumer built against $PREFIX"

SWEEPS=8  # the obstacle is inside the stopping distance from ~5.1 s of scene time: 7 sweeps of >= 0.85 s
fd_start consumer "$FD_TMP/consumer_build/braking_consumer" --profile "$PREFIX/share/focusdepth/dds/local.xml"
fd_wait_line "$FD_TMP/consumer.err" "ready" 20 >/dev/null || fd_fail "braking_consumer did not start"
DEMO_SWEEPS=$SWEEPS DEMO_OUT=$FD_TMP/demo "$PREFIX/bin/focusdepth-demo" >"$FD_TMP/demo.out" 2>&1 ||
  fd_fail "focusdepth-demo from $PREFIX/bin: $(tail -n 20 "$FD_TMP/demo.out")"
grep -q "ends with BRAKE" "$FD_TMP/demo.out" || fd_fail "installed demo: $(tail -n 5 "$FD_TMP/demo.out")"
# The last decision (transient local, reliable) follows the last map by a few milliseconds.
fd_wait_line "$FD_TMP/consumer.out" "^decision sweep $SWEEPS BRAKE " 10 >/dev/null ||
  fd_fail "braking_consumer saw no BRAKE decision for sweep $SWEEPS: $(tail -n 4 "$FD_TMP/consumer.out")"
fd_stop consumer || fd_fail "braking_consumer did not stop cleanly on SIGTERM"

maps=$(grep -Ec '^map sweep [0-9]+ [0-9]+x[0-9]+ coverage ' "$FD_TMP/consumer.out")
decisions=$(grep -Ec '^decision sweep [0-9]+ (CLEAR|WARN|BRAKE|FAULT) ' "$FD_TMP/consumer.out")
((maps == SWEEPS)) || fd_fail "braking_consumer printed $maps maps, the demo made $SWEEPS: $(cat "$FD_TMP/consumer.out")"
((decisions >= SWEEPS)) || fd_fail "braking_consumer printed $decisions decisions for $SWEEPS sweeps"
# Its own reading of the last map through focusdepth::brake sees the obstacle brake_monitor braked for.
grep -E "^map sweep $SWEEPS .* nearest [0-9.]+ m" "$FD_TMP/consumer.out" >/dev/null ||
  fd_fail "the installed brake rule found no obstacle in the last map: $(grep "^map sweep $SWEEPS " "$FD_TMP/consumer.out")"
fd_log "braking_consumer: $maps maps, $decisions decisions; last: $(grep '^decision' "$FD_TMP/consumer.out" | tail -n 1)"
