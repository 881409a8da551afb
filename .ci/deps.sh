#!/usr/bin/env bash
# Installs the Debian 12 packages that build, run and test the project. Idempotent: when every
# package is already installed it does nothing (no apt-get update either).
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config ccache clang-format clang-tidy
  # core (liburdfdom-dev: URDF parsing)
  libeigen3-dev coinor-libipopt-dev liburdfdom-dev
  # service
  libgrpc++-dev libprotobuf-dev protobuf-compiler protobuf-compiler-grpc grpc-proto
  libspdlog-dev libfmt-dev libcli11-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # KDL: an independent kinematics/dynamics implementation for the SpatialArm tests and bench
  liborocos-kdl-dev libkdl-parser-dev
  # FCL: the independent oracle of the collision tests (signed distances, dense path checks)
  libfcl-dev
  python3-grpcio python3-protobuf python3-scipy python3-numpy python3-yaml
  # the Python client package (client/python): an offline pip install into a venv
  python3-venv python3-pip python3-setuptools python3-wheel
  # the figures rendered in headless Chromium (tests/client/figure_pixels_test.py): the browser,
  # PNG decoding, and the font the SVGs name
  chromium python3-pil fonts-dejavu-core
  # fuzzing (.ci/fuzz.sh): clang's libFuzzer and sanitizer runtimes; openssl for the TLS tests
  clang-14 libclang-rt-14-dev openssl
)
if [[ "${GEODESIC_WITH_CONTAINER_TOOLS:-0}" == 1 ]]; then
  packages+=(podman buildah runc debootstrap uidmap netavark aardvark-dns iptables
             fuse-overlayfs slirp4netns)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  exit 0
fi
echo "Installing: ${missing[*]}" >&2
sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get -o DPkg::Lock::Timeout=120 update -qq
"${sudo_cmd[@]}" apt-get -o DPkg::Lock::Timeout=120 install -y -qq --no-install-recommends \
  "${missing[@]}"
