#!/usr/bin/env bash
# The container image end to end:
#   1. builds it with docker/build-image.sh (docker, else podman on a local debootstrap base);
#   2. runs it the way the Kubernetes manifest does (read-only root, no capabilities, no new
#      privileges), with the gRPC port published on 127.0.0.1 only;
#   3. waits until the image's own HEALTHCHECK passes;
#   4. solves the paper's 2R two-point example (case a) with the CLI inside the container, and
#      checks it against a closed form computed here: under the arc-length metric the end
#      effector moves on a straight line, so the geodesic's length is |p(q1) - p(q0)| = sqrt(3);
#      checks it against the CLI's initial-value shooting from the same start, too;
#   5. reaches the published port from the host CLI;
#   6. stops the container (SIGTERM) while a solve is in flight: the solve completes and the
#      server exits 0 within the grace period.
# Where no container tooling works, it fails loudly: it never passes or skips silently.
#
# With HOST_SERVER the image packages the host's binaries (build-image.sh --prebuilt): the
# runtime image is tested with the binaries the rest of the suite has tested, without compiling
# the project a second time inside the build stage.
#
# usage: image_test.sh REPO_ROOT HOST_CLI [HOST_SERVER]
set -euo pipefail

repo=${1:?usage: image_test.sh REPO_ROOT HOST_CLI [HOST_SERVER]}
host_cli=${2:?usage: image_test.sh REPO_ROOT HOST_CLI [HOST_SERVER]}
host_server=${3:-}
tag=${GEODESIC_TEST_IMAGE:-localhost/geodesic:test}
name=geodesic-image-test-$$
grace=30       # podman/docker stop timeout, s (then SIGKILL: exit 137)
drain=20       # the server's own drain grace, s (< grace)
py=/usr/bin/python3
work=$(mktemp -d)
t_start=$SECONDS

banner() {
  {
    echo "=================================================================================="
    echo "IMAGE TEST FAILED: $*"
    echo "=================================================================================="
  } >&2
}
failed=0
fail() {
  failed=1
  banner "$@"
  exit 1
}
step() { echo "--- [$((SECONDS - t_start)) s] $*"; }

# -- Tooling ---------------------------------------------------------------------------------
# shellcheck source=docker/podman-common.sh
source "$repo/docker/podman-common.sh"
if command -v docker >/dev/null && timeout 20 docker info >/dev/null 2>&1; then
  engine=docker
  ctr() { docker "$@"; }
  ulimits=()
elif command -v podman >/dev/null; then
  engine=podman
  ctr() { geodesic_podman "$@"; }
  mapfile -t ulimits < <(geodesic_podman_ulimits)
  # No systemd here to run podman's periodic health timer: the test runs the image's
  # HEALTHCHECK itself with `podman healthcheck run`.
  ulimits+=(--health-interval disable)
  timeout 60 podman info >/dev/null 2>"$work/info.err" ||
    fail "podman is installed but does not work here: $(cat "$work/info.err")"
else
  fail "NO CONTAINER TOOLING: no Docker engine answers 'docker info' and podman is not" \
    "installed. Install podman, buildah, runc and debootstrap" \
    "(GEODESIC_WITH_CONTAINER_TOOLS=1 bash .ci/deps.sh). The image cannot be tested."
fi
[[ -x $host_cli ]] || fail "host CLI $host_cli is not built"

cleanup() {
  local rc=$?
  if ctr inspect "$name" >/dev/null 2>&1; then
    if ((rc != 0)); then
      echo "--- last container logs:" >&2
      ctr logs "$name" 2>&1 | tail -n 40 >&2 || true
    fi
    ctr rm -f "$name" >/dev/null 2>&1 || true
  fi
  rm -rf "$work"
  if ((rc != 0 && !failed)); then banner "unexpected exit code $rc (see above)"; fi
}
trap cleanup EXIT

# -- 1. Build --------------------------------------------------------------------------------
prebuilt=()
[[ -n $host_server ]] && prebuilt=(--prebuilt "$host_server" "$host_cli")
step "building $tag with docker/build-image.sh ($engine${host_server:+, prebuilt host binaries})"
t0=$SECONDS
GEODESIC_ENGINE=$engine GEODESIC_IMAGE=$tag bash "$repo/docker/build-image.sh" "${prebuilt[@]}" ||
  fail "docker/build-image.sh failed"
build_s=$((SECONDS - t0))
size=$(ctr image inspect --format '{{.Size}}' "$tag")
step "built in ${build_s} s; image size $((size / 1000000)) MB ($size bytes)"

# -- 2. Run ----------------------------------------------------------------------------------
step "starting container $name"
ctr run -d --name "$name" "${ulimits[@]}" \
  --read-only --tmpfs /tmp --cap-drop ALL --security-opt no-new-privileges \
  -p 127.0.0.1::50051 -e GEODESIC_SHUTDOWN_GRACE_SECONDS=$drain -e GEODESIC_MAX_NODES=60000 "$tag" >/dev/null ||
  fail "'$engine run' could not start the image: the container runtime does not work here"

# -- 3. Healthy ------------------------------------------------------------------------------
healthy=0
for _ in $(seq 1 60); do
  if [[ $(ctr inspect --format '{{.State.Running}}' "$name") != true ]]; then
    fail "the container exited before becoming healthy"
  fi
  if [[ $engine == podman ]]; then
    # Runs the image's HEALTHCHECK command now (no systemd timer needed).
    if ctr healthcheck run "$name" >/dev/null 2>&1; then healthy=1; break; fi
  elif [[ $(docker inspect --format '{{.State.Health.Status}}' "$name") == healthy ]]; then
    healthy=1
    break
  fi
  sleep 1
done
((healthy)) || fail "the container did not report healthy within 60 s"
step "container healthy: $(ctr inspect --format '{{.State.Health.Status}}' "$name" 2>/dev/null)"
user=$(ctr exec "$name" id -u)
[[ $user == 10001 ]] || fail "the server runs as uid $user, not 10001"

# -- 4. The paper's 2R two-point example, inside the container -------------------------------
step "solve --example a (inside the container)"
ctr exec "$name" geodesic solve --example a --format json --deadline 60 >"$work/solve.json" ||
  fail "geodesic solve --example a failed inside the container"
ctr exec "$name" geodesic shoot --example a --format json --deadline 60 >"$work/shoot.json" ||
  fail "geodesic shoot --example a failed inside the container"
"$py" "$(dirname "$0")/check_paper_2r.py" "$work/solve.json" "$work/shoot.json" ||
  fail "the container's answer to the paper's 2R example is wrong"
# The real arms are built in, and their URDFs ship in the image.
# (The list is read whole before grep: under pipefail `grep -q` would fail the CLI's write.)
robots=$(ctr exec "$name" geodesic robots --format csv --deadline 30) ||
  fail "geodesic robots failed in the container"
grep -q '^panda,' <<<"$robots" || fail "the container's server does not list the built-in panda"
ctr exec "$name" test -s /usr/share/geodesic/robots/panda.urdf ||
  fail "the image lacks /usr/share/geodesic/robots/panda.urdf"

# -- 5. From the host, through the published port --------------------------------------------
hostport=$(ctr port "$name" 50051/tcp | head -n1)
hostport=${hostport/0.0.0.0/127.0.0.1}
[[ $hostport == 127.0.0.1:* ]] || fail "port 50051 is not published on 127.0.0.1 ($hostport)"
step "host CLI against $hostport"
"$host_cli" health --server "$hostport" --deadline 10 ||
  fail "the host CLI cannot reach the server through $hostport"

# -- 6. SIGTERM with a solve in flight -------------------------------------------------------
# A two-point solve that takes seconds (3R, N = 60000, unpolished, through Ipopt: ~6 s on an
# idle core, ~2 s per Ipopt iteration, so it is still running when the stop arrives; the default
# Newton back end would finish it in ~0.6 s; the local search: one solve, not the default
# multi-start of coarse ones), started from the host; the stop is sent once its streamed
# progress shows it running, and the drain must let it finish.
step "stop (SIGTERM, grace ${grace} s) with a solve in flight"
"$host_cli" solve --example c --nodes 60000 --no-polish --method ipopt --search local --samples 11 \
  --format json --deadline 60 --progress on --server "$hostport" >"$work/inflight.json" 2>"$work/inflight.err" &
inflight=$!
for _ in $(seq 1 300); do
  grep -q 'iteration 1 ' "$work/inflight.err" && break
  kill -0 "$inflight" 2>/dev/null || break
  sleep 0.1
done
grep -q 'iteration 1 ' "$work/inflight.err" ||
  fail "the solve meant to be in flight shows no progress: $(tr '\r' '\n' <"$work/inflight.err" | tail -n 3)"
t0=$(date +%s.%N)
ctr stop -t "$grace" "$name" >/dev/null || fail "'$engine stop' failed"
stop_s=$("$py" -c "import sys; print(f'{float(sys.argv[2]) - float(sys.argv[1]):.2f}')" \
  "$t0" "$(date +%s.%N)")
exit_code=$(ctr inspect --format '{{.State.ExitCode}}' "$name")
inflight_rc=0
wait "$inflight" || inflight_rc=$?
ctr logs "$name" >"$work/server.log" 2>&1 || true
step "container stopped in ${stop_s} s with exit code $exit_code; in-flight solve exit $inflight_rc"
[[ $exit_code == 0 ]] ||
  fail "the server exited $exit_code after SIGTERM (137 = killed after the ${grace} s grace)"
grep -q shutdown_complete "$work/server.log" ||
  fail "the server log has no shutdown_complete event:$(tail -n 5 "$work/server.log")"
"$py" -c "import sys; sys.exit(0 if float(sys.argv[1]) < float(sys.argv[2]) else 1)" \
  "$stop_s" "$grace" || fail "the stop took ${stop_s} s, not within the ${grace} s grace"
grep -E -q 'in_flight("?[:=])[1-9]' "$work/server.log" ||
  fail "the server saw no call in flight at SIGTERM, so the drain was not tested"
((inflight_rc == 0)) ||
  fail "the solve in flight during SIGTERM failed (exit $inflight_rc): $(cat "$work/inflight.err")"

step "image test passed: build ${build_s} s, image $((size / 1000000)) MB, stop ${stop_s} s"
