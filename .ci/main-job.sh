#!/usr/bin/env bash
# The main job (README: "Run the service"). Installs what it needs, builds the server and the
# CLI, starts the server on loopback, runs the paper's 2R example through the CLI (summary on
# stdout, figures in out/), and stops the server with SIGTERM.
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/deps.sh

build=${GEODESIC_BUILD_DIR:-build}
cmake -S . -B "$build" -G Ninja >/dev/null  # the test command's build directory
ninja -C "$build" -j "$(nproc)" geodesic_server geodesic_cli

addr=${GEODESIC_LISTEN:-127.0.0.1:50051}
cli=("$build/client/geodesic")
"$build/server/geodesic_server" --listen "$addr" &
server_pid=$!
trap 'kill -TERM "$server_pid" 2>/dev/null || true; wait "$server_pid" 2>/dev/null || true' EXIT

for _ in $(seq 1 100); do
  "${cli[@]}" health --server "$addr" --deadline 1 >/dev/null 2>&1 && break
  kill -0 "$server_pid" 2>/dev/null || { echo "server exited early" >&2; exit 1; }
  sleep 0.1
done

mkdir -p out
echo "== Paper case (a): planar 2R, arc-length metric, two-point geodesic"
"${cli[@]}" solve --server "$addr" --example a --plot out/paper-2r-arc-length.svg
echo
echo "== Paper case (b): planar 2R, kinetic-energy metric, initial-value geodesic"
"${cli[@]}" shoot --server "$addr" --example b --t-final 3 --rows 7
echo
echo "Figure (joint angles and rates, end-effector path against the joint-interpolation"
echo "baseline, metric speed): out/paper-2r-arc-length.svg"
