# The geodesic solver service with Docker Compose (or podman-compose, which reads the same file).
#
# One replica, on an ephemeral host port of 127.0.0.1 (`docker compose port geodesic 50051`
# prints it):
#   docker compose -f docker/compose.yaml up -d
# Several replicas: no container name and no fixed host port, so a service scales as is:
#   docker compose -f docker/compose.yaml up -d --scale geodesic=3
# Compose's DNS answers the service name with every replica's address, so a client on the
# compose network balances over all of them with round_robin:
#   docker compose -f docker/compose.yaml run --rm cli solve --server dns:///geodesic:50051 ...
# Build the image first with docker/build-image.sh (or let `docker compose build` do it).
name: geodesic

services:
  geodesic:
    image: localhost/geodesic:latest
    build:
      context: ..
      dockerfile: docker/Dockerfile
    environment:
      GEODESIC_LISTEN: "0.0.0.0:50051"
    # Connections close after 5 min (1 min grace for calls in flight) so that long-lived
    # clients rebalance; SIGTERM drains for up to 30 s, within stop_grace_period.
    command: ["--max-connection-age-ms=300000", "--max-connection-age-grace-ms=60000",
              "--shutdown-grace-seconds=30"]
    ports:
      # Host side: loopback, port chosen by the engine (one per replica).
      - "127.0.0.1::50051"
    healthcheck:
      test: ["CMD", "/usr/local/bin/geodesic", "health", "--server", "127.0.0.1:50051",
             "--deadline", "3"]
      interval: 10s
      timeout: 5s
      retries: 3
      start_period: 10s
    # SIGTERM: the server reports NOT_SERVING, drains in-flight calls, exits 0.
    stop_signal: SIGTERM
    stop_grace_period: 40s
    restart: unless-stopped
    user: "10001:10001"
    read_only: true
    tmpfs:
      - /tmp
    security_opt:
      - no-new-privileges:true
    cap_drop:
      - ALL
    ulimits:
      nofile:
        soft: 16384
        hard: 16384
    deploy:
      resources:
        limits:
          cpus: "2"
          memory: 1g
        reservations:
          cpus: "0.5"
          memory: 256m

  # The CLI on the compose network, for one-off queries against all replicas:
  #   docker compose -f docker/compose.yaml run --rm cli health --server dns:///geodesic:50051
  cli:
    image: localhost/geodesic:latest
    profiles: ["tools"]
    entrypoint: ["/usr/local/bin/geodesic"]
    command: ["--help"]
    depends_on:
      geodesic:
        condition: service_healthy
    user: "10001:10001"
    read_only: true
    security_opt:
      - no-new-privileges:true
    cap_drop:
      - ALL
