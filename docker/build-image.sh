#!/usr/bin/env bash
# Builds the geodesic service image from docker/Dockerfile.
#
# With a Docker engine (`docker info` answers) it runs `docker build` on the registry's
# debian:bookworm. Without one it uses podman (or buildah) on a local Debian 12 base image made
# by `debootstrap --variant=minbase bookworm`, because no container registry may be reachable.
# The debootstrap result is cached as a tarball under $GEODESIC_IMAGE_CACHE and the base image is
# reused while it exists, so only the first run on a machine pays for debootstrap.
#
# Usage: docker/build-image.sh [--tag TAG] [--engine docker|podman|buildah] [--base-only]
#                              [--rebuild-base] [--no-cache] [--prebuilt SERVER CLI]
#
# --prebuilt SERVER CLI: package these binaries (built on a Debian 12 host) instead of compiling
# in the build stage: the runtime stage is the same, the compile is skipped. The test suite uses
# it to test the image with the binaries it has just tested; releases compile.
# Environment:
#   GEODESIC_IMAGE         image tag to build (default localhost/geodesic:latest)
#   GEODESIC_IMAGE_CACHE   where the base tarball is cached (default /var/cache/geodesic-image)
#   GEODESIC_ENGINE        docker, podman or buildah (default: the first that works, in that order)
#   GEODESIC_DEBIAN_MIRROR Debian mirror for debootstrap (default: the host's apt sources)
#   GEODESIC_BUILD_JOBS    parallel compile jobs inside the build stage (default 2)
#
# Idempotent: a second run reuses the base image and the engine's layer cache. Every failure
# stops the script with a message that says which step failed.
set -euo pipefail

readonly BASE_TAG=localhost/bookworm-base:latest
# Bump when make_base_tarball changes: a base image or tarball of another version is remade.
readonly BASE_VERSION=2
readonly SUITE=bookworm

die() {
  echo "build-image.sh: ERROR: $*" >&2
  exit 1
}
log() { echo "build-image.sh: $*" >&2; }

repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
tag=${GEODESIC_IMAGE:-localhost/geodesic:latest}
engine=${GEODESIC_ENGINE:-}
cache_dir=${GEODESIC_IMAGE_CACHE:-/var/cache/geodesic-image}
jobs=${GEODESIC_BUILD_JOBS:-2}
base_only=0
rebuild_base=0
no_cache=()
prebuilt=()

while (($#)); do
  case $1 in
    --tag) tag=${2:?--tag needs a value}; shift 2 ;;
    --engine) engine=${2:?--engine needs a value}; shift 2 ;;
    --base-only) base_only=1; shift ;;
    --rebuild-base) rebuild_base=1; shift ;;
    --no-cache) no_cache=(--no-cache); shift ;;
    --prebuilt)
      prebuilt=("${2:?--prebuilt needs SERVER and CLI}" "${3:?--prebuilt needs SERVER and CLI}")
      shift 3
      ;;
    -h | --help) sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done

# shellcheck source=docker/podman-common.sh
source "$repo_root/docker/podman-common.sh"
mapfile -t ulimits < <(geodesic_podman_ulimits)

pick_engine() {
  if [[ -n $engine ]]; then
    command -v "$engine" >/dev/null || die "GEODESIC_ENGINE/--engine '$engine' is not installed"
    return
  fi
  if command -v docker >/dev/null && timeout 20 docker info >/dev/null 2>&1; then
    engine=docker
  elif command -v podman >/dev/null && timeout 60 podman info >/dev/null 2>&1; then
    engine=podman
  elif command -v buildah >/dev/null && timeout 60 buildah info >/dev/null 2>&1; then
    engine=buildah
  else
    die "no container engine works here: 'docker info' fails (no engine?), and podman/buildah" \
      "are missing or broken. Install podman, buildah and debootstrap" \
      "(GEODESIC_WITH_CONTAINER_TOOLS=1 bash .ci/deps.sh)."
  fi
}

# The host's Debian mirror: the first non-security URI of its apt sources.
host_mirror() {
  local uri
  uri=$(grep -hs -E '^URIs:' /etc/apt/sources.list.d/*.sources 2>/dev/null |
    awk '{print $2}' | grep -v -- '-security' | grep -m1 debian || true)
  if [[ -z $uri ]]; then
    uri=$(grep -hs -E '^deb ' /etc/apt/sources.list /etc/apt/sources.list.d/*.list 2>/dev/null |
      grep -v -- '-security' | awk '{print $2}' | grep -m1 debian || true)
  fi
  echo "${uri:-http://deb.debian.org/debian}"
}

# podman and buildah share /var/lib/containers/storage, so either one sees the base image.
# True when the base image exists and was made by this version of the script.
base_exists() {
  local version
  if [[ $engine == buildah ]]; then
    version=$(buildah inspect --type image \
      --format '{{index .OCIv1.Config.Labels "geodesic.base-version"}}' "$BASE_TAG" 2>/dev/null)
  else
    version=$(geodesic_podman image inspect \
      --format '{{index .Config.Labels "geodesic.base-version"}}' "$BASE_TAG" 2>/dev/null)
  fi
  [[ $version == "$BASE_VERSION" ]]
}

# Writes the base tarball: a debootstrap minbase root filesystem with apt sources laid out like
# the official debian:bookworm image (main, updates and security), slimmed like
# debian:bookworm-slim (no docs but copyrights, no man pages, no translations: 127 -> 80 MB),
# also for the packages installed later.
make_base_tarball() {
  local tarball=$1 mirror security rootfs
  command -v debootstrap >/dev/null ||
    die "debootstrap is not installed (apt-get install debootstrap); it makes the base image"
  [[ $(id -u) -eq 0 ]] || die "debootstrap needs root to create the base image"
  mirror=${GEODESIC_DEBIAN_MIRROR:-$(host_mirror)}
  security=${GEODESIC_DEBIAN_SECURITY_MIRROR:-${mirror%/debian}/debian-security}
  mkdir -p "$cache_dir" || die "cannot create cache directory $cache_dir"
  rootfs=$(mktemp -d "$cache_dir/rootfs.XXXXXX")
  # shellcheck disable=SC2064
  trap "rm -rf '$rootfs'" EXIT
  log "debootstrap --variant=minbase $SUITE from $mirror (a few minutes, once per machine)"
  debootstrap --variant=minbase "$SUITE" "$rootfs" "$mirror" >"$cache_dir/debootstrap.log" 2>&1 ||
    die "debootstrap failed; see $cache_dir/debootstrap.log (tail below)
$(tail -n 20 "$cache_dir/debootstrap.log")"
  rm -f "$rootfs/etc/apt/sources.list"
  cat >"$rootfs/etc/apt/sources.list.d/debian.sources" <<EOF
Types: deb
URIs: $mirror
Suites: $SUITE $SUITE-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb
URIs: $security
Suites: $SUITE-security
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
EOF
  cat >"$rootfs/etc/dpkg/dpkg.cfg.d/geodesic-slim" <<EOF
path-exclude /usr/share/doc/*
path-include /usr/share/doc/*/copyright
path-exclude /usr/share/man/*
path-exclude /usr/share/groff/*
path-exclude /usr/share/info/*
path-exclude /usr/share/lintian/*
path-exclude /usr/share/linda/*
path-exclude /usr/share/locale/*
path-include /usr/share/locale/locale.alias
EOF
  find "$rootfs/usr/share/doc" -mindepth 1 ! -type d ! -name copyright -delete
  find "$rootfs/usr/share/doc" -mindepth 1 -depth -type d -empty -delete
  find "$rootfs/usr/share/locale" -mindepth 1 -maxdepth 1 ! -name locale.alias -exec rm -rf {} +
  rm -rf "$rootfs"/usr/share/{man,groff,info,lintian,linda}/*
  # As in the official image: no package lists or caches; the engine provides resolv.conf and
  # hostname at run time.
  rm -rf "$rootfs"/var/lib/apt/lists/* "$rootfs"/var/cache/apt/*.bin \
    "$rootfs"/var/cache/apt/archives/*.deb "$rootfs"/var/log/* "$rootfs"/tmp/*
  : >"$rootfs/etc/resolv.conf"
  : >"$rootfs/etc/hostname"
  tar --numeric-owner --xattrs -C "$rootfs" -cf "$tarball.partial" . ||
    die "cannot write $tarball.partial"
  mv "$tarball.partial" "$tarball"
  rm -rf "$rootfs"
  trap - EXIT
}

ensure_base() {
  local tarball=$cache_dir/$SUITE-minbase-v$BASE_VERSION.tar
  if ((rebuild_base)); then
    rm -f "$tarball"
  elif base_exists; then
    log "reusing base image $BASE_TAG"
    return
  fi
  if [[ ! -s $tarball ]]; then
    make_base_tarball "$tarball"
  fi
  log "importing $tarball as $BASE_TAG"
  local changes=(--change 'ENV PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin'
    --change "LABEL geodesic.base-version=$BASE_VERSION"
    --change 'CMD ["bash"]')
  if [[ $engine == buildah ]]; then
    # buildah has no import: build a one-layer image from the tarball.
    local ctr
    ctr=$(buildah from scratch) || die "buildah from scratch failed"
    buildah add "$ctr" "$tarball" / >/dev/null || die "buildah add $tarball failed"
    buildah config --env PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
      --label "geodesic.base-version=$BASE_VERSION" --cmd bash "$ctr" ||
      die "buildah config failed"
    buildah commit --rm "$ctr" "$BASE_TAG" >/dev/null || die "buildah commit failed"
  else
    geodesic_podman import --quiet "${changes[@]}" "$tarball" "$BASE_TAG" >/dev/null ||
      die "podman import of $tarball failed (delete it to force a new debootstrap)"
  fi
}

# Stages prebuilt binaries where the Dockerfile's build stage takes them with BINARIES=prebuilt.
stage_prebuilt() {
  local stage=$repo_root/.image-prebuilt
  rm -rf "$stage"
  mkdir -p "$stage/bin"
  trap 'rm -rf "$repo_root/.image-prebuilt"' EXIT
  [[ -x ${prebuilt[0]} && -x ${prebuilt[1]} ]] ||
    die "--prebuilt: ${prebuilt[*]} are not both executables"
  install -s -m 0755 "${prebuilt[0]}" "$stage/bin/geodesic_server"
  install -s -m 0755 "${prebuilt[1]}" "$stage/bin/geodesic"
  "$repo_root/docker/runtime-packages.sh" "$stage"/bin/* >"$stage/runtime-packages.txt" ||
    die "cannot list the runtime packages of the prebuilt binaries"
  log "prebuilt binaries staged; runtime packages: $(tr '\n' ' ' <"$stage/runtime-packages.txt")"
}

pick_engine
log "engine: $engine; image: $tag"
common_args=(-f "$repo_root/docker/Dockerfile" -t "$tag" --build-arg "BUILD_JOBS=$jobs"
  "${no_cache[@]}")
if ((${#prebuilt[@]})); then
  stage_prebuilt
  common_args+=(--build-arg BINARIES=prebuilt)
fi
case $engine in
  docker)
    ((base_only)) && { log "--base-only: docker uses debian:bookworm, nothing to do"; exit 0; }
    DOCKER_BUILDKIT=1 docker build "${common_args[@]}" "$repo_root" || die "docker build failed"
    ;;
  podman | buildah)
    ensure_base
    ((base_only)) && exit 0
    # --pull=never: the base is local by construction, and no registry is reachable anyway.
    # --format docker: the OCI format has no HEALTHCHECK (podman would drop it with a warning).
    build=(geodesic_podman build)
    runtime=$(geodesic_podman_runtime)
    [[ $engine == buildah ]] && build=(buildah ${runtime:+--runtime "$runtime"} bud)
    "${build[@]}" --pull=never --layers --format docker "${ulimits[@]}" \
      --build-arg "BASE_IMAGE=${BASE_TAG%:*}" \
      "${common_args[@]}" "$repo_root" || die "$engine build failed (see the output above)"
    ;;
  *) die "unknown engine '$engine' (docker, podman or buildah)" ;;
esac
log "built $tag"
