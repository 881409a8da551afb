# shellcheck shell=bash
# Sourced by docker/build-image.sh and tests/docker/*: how to call podman on machines like CI's.
#
# - Runtime: crun fails on hybrid cgroup hierarchies ("cgroups in hybrid mode not supported"),
#   so runc is preferred when it is installed. Override with GEODESIC_OCI_RUNTIME.
# - Ulimits: podman asks for nofile=1048576 by default, which fails where the caller's hard
#   limits are lower (this machine: nofile 20000; nproc is capped at 32768 further up).
#   GEODESIC_PODMAN_ULIMITS overrides the flags, e.g. "" for none.

geodesic_podman_runtime() {
  if [[ -n ${GEODESIC_OCI_RUNTIME:-} ]]; then
    echo "$GEODESIC_OCI_RUNTIME"
  elif command -v runc >/dev/null; then
    echo runc
  fi
}

# podman with the global flags that make it work here: geodesic_podman run ...
geodesic_podman() {
  local runtime
  runtime=$(geodesic_podman_runtime)
  podman ${runtime:+--runtime "$runtime"} "$@"
}

# Prints the --ulimit flags for podman run/build, one per line.
geodesic_podman_ulimits() {
  if [[ -n ${GEODESIC_PODMAN_ULIMITS+set} ]]; then
    local flag
    # shellcheck disable=SC2086 # word splitting wanted: "--ulimit a --ulimit b"
    for flag in $GEODESIC_PODMAN_ULIMITS; do echo "$flag"; done
    return
  fi
  local nofile nproc
  nofile=$(ulimit -Hn)
  nproc=$(ulimit -Hu)
  [[ $nofile == unlimited || $nofile -gt 16384 ]] && nofile=16384
  [[ $nproc == unlimited || $nproc -gt 32768 ]] && nproc=32768
  printf '%s\n' --ulimit "nofile=$nofile:$nofile" --ulimit "nproc=$nproc:$nproc"
}
