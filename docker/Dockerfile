# The geodesic solver service: geodesic_server and the geodesic CLI on Debian 12.
#
# Build with docker/build-image.sh (docker where an engine answers, else podman/buildah on a local
# debootstrap base), or by hand from the repository root:
#   docker build -f docker/Dockerfile -t geodesic .
#   podman build --format docker --build-arg BASE_IMAGE=localhost/bookworm-base \
#     -f docker/Dockerfile -t geodesic .
# (--format docker: the OCI image format has no HEALTHCHECK.)

# debian:bookworm-slim from a registry, or a local base such as localhost/bookworm-base made by
# `debootstrap --variant=minbase bookworm` where no registry is reachable.
ARG BASE_IMAGE=debian:bookworm-slim
# ---------------------------------------------------------------------------------------------
# The binaries, in /out: bin/geodesic_server, bin/geodesic, runtime-packages.txt.
# BINARIES=compile (the default, the release image) compiles them here. BINARIES=prebuilt takes
# binaries built on a Debian 12 host, staged by `build-image.sh --prebuilt SERVER CLI` into
# .image-prebuilt/: CI tests the runtime image with the binaries it has just tested instead of
# compiling everything a second time. (One stage with a switch, not `FROM ${BINARIES}`: buildah
# 1.28 does not build a stage that is only named through a build argument.)
FROM ${BASE_IMAGE} AS build
ARG BINARIES=compile
ARG DEBIAN_FRONTEND=noninteractive
# Only what compiling the server and the CLI needs (no tests, no benchmarks).
RUN case "${BINARIES}" in compile|prebuilt) ;; \
      *) echo "BINARIES must be compile or prebuilt, not '${BINARIES}'" >&2; exit 1 ;; esac \
 && if [ "${BINARIES}" = compile ]; then \
      apt-get -o Acquire::Languages=none update \
      && apt-get install -y --no-install-recommends \
           g++ cmake ninja-build pkg-config ccache \
           libeigen3-dev coinor-libipopt-dev libblas-dev liblapack-dev \
           libgrpc++-dev libprotobuf-dev protobuf-compiler protobuf-compiler-grpc grpc-proto \
           liburdfdom-dev \
           libspdlog-dev libfmt-dev libcli11-dev \
      && rm -rf /var/lib/apt/lists/*; \
    fi

COPY . /src
ARG BUILD_JOBS=2
ENV CCACHE_DIR=/root/.cache/ccache
# The ccache cache mount survives between builds on one machine, so a source change recompiles
# only what it touches.
RUN --mount=type=cache,target=/root/.cache/ccache \
    if [ "${BINARIES}" = prebuilt ]; then \
      test -x /src/.image-prebuilt/bin/geodesic_server && test -x /src/.image-prebuilt/bin/geodesic \
      && test -s /src/.image-prebuilt/runtime-packages.txt \
      && cp -a /src/.image-prebuilt /out; \
    else \
      cmake -S /src -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release \
        -DGEODESIC_BUILD_TESTS=OFF -DGEODESIC_BUILD_BENCHMARKS=OFF \
      && ninja -C /build -j"${BUILD_JOBS}" geodesic_server geodesic_cli \
      && mkdir -p /out/bin \
      && install -s -m 0755 "$(find /build -type f -name geodesic_server -perm -u+x | head -n1)" \
           /out/bin/geodesic_server \
      && install -s -m 0755 "$(find /build -type f -name geodesic -perm -u+x | head -n1)" \
           /out/bin/geodesic \
      && /src/docker/runtime-packages.sh /out/bin/* > /out/runtime-packages.txt; \
    fi \
 && echo "runtime packages:" $(cat /out/runtime-packages.txt)

# ---------------------------------------------------------------------------------------------
FROM ${BASE_IMAGE} AS runtime
ARG DEBIAN_FRONTEND=noninteractive
COPY --from=build /out/runtime-packages.txt /tmp/runtime-packages.txt
# Exactly the packages owning the binaries' shared libraries; no docs or man pages (copyright
# files stay).
RUN printf '%s\n' 'path-exclude=/usr/share/doc/*' 'path-include=/usr/share/doc/*/copyright' \
      'path-exclude=/usr/share/man/*' 'path-exclude=/usr/share/info/*' \
      'path-exclude=/usr/share/locale/*' > /etc/dpkg/dpkg.cfg.d/01-geodesic-nodoc \
 && apt-get -o Acquire::Languages=none update \
 && xargs -a /tmp/runtime-packages.txt apt-get install -y --no-install-recommends \
 && apt-get clean \
 && rm -rf /var/lib/apt/lists/* /var/cache/apt/* /var/log/apt /var/log/dpkg.log \
      /tmp/runtime-packages.txt \
 && groupadd --system --gid 10001 geodesic \
 && useradd --system --uid 10001 --gid 10001 --no-create-home --home-dir /nonexistent \
      --shell /usr/sbin/nologin geodesic

COPY --from=build /out/bin/ /usr/local/bin/
# The built-in real arms' URDFs (compiled into the server too) with their provenance and
# licence notes, for clients that want to send or inspect them.
COPY core/robots/ /usr/share/geodesic/robots/

# Numeric, so that Kubernetes' runAsNonRoot can verify it without reading /etc/passwd.
USER 10001:10001
# Inside the container the server must listen on all interfaces (its default is loopback only).
ENV GEODESIC_LISTEN=0.0.0.0:50051
# Drain for less than `docker stop`'s default 10 s, so that a plain stop exits cleanly (0), not
# by SIGKILL. compose.yaml and the Kubernetes manifests raise both.
ENV GEODESIC_SHUTDOWN_GRACE_SECONDS=8
EXPOSE 50051
HEALTHCHECK --interval=10s --timeout=5s --start-period=10s --retries=3 \
  CMD ["/usr/local/bin/geodesic", "health", "--server", "127.0.0.1:50051", "--deadline", "3"]
# The server drains in-flight calls on SIGTERM, then exits 0. Exec form, so that it is PID 1 and
# receives the signal itself.
STOPSIGNAL SIGTERM
ENTRYPOINT ["/usr/local/bin/geodesic_server"]
