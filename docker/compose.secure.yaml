# TLS and a bearer token on top of compose.yaml: the secrets are files on the host, mounted
# read-only at /run/secrets/<name> (compose file secrets), and named to the server and the CLI
# by environment variables. Nothing secret is in this file or in the image.
#
#   docker compose -f docker/compose.yaml -f docker/compose.secure.yaml up -d
#   docker compose -f docker/compose.yaml -f docker/compose.secure.yaml run --rm cli \
#     solve --example a --server dns:///geodesic:50051 --tls-server-name geodesic
#
# Make the files first (docker/README.md, "TLS and tokens"): a CA (ca.crt), the server's
# certificate for the name "geodesic" (server.crt, server.key) and a token file (token), in
# ./secrets/ next to this file or wherever the paths below point.
secrets:
  geodesic_tls_cert:
    file: ./secrets/server.crt
  geodesic_tls_key:
    file: ./secrets/server.key
  geodesic_tls_ca:
    file: ./secrets/ca.crt
  geodesic_token:
    file: ./secrets/token

services:
  geodesic:
    secrets: [geodesic_tls_cert, geodesic_tls_key, geodesic_tls_ca, geodesic_token]
    environment:
      GEODESIC_TLS_CERT: /run/secrets/geodesic_tls_cert
      GEODESIC_TLS_KEY: /run/secrets/geodesic_tls_key
      # Mutual TLS as well: uncomment to require client certificates signed by the CA.
      # GEODESIC_TLS_CLIENT_CA: /run/secrets/geodesic_tls_ca
      GEODESIC_AUTH_TOKEN_FILE: /run/secrets/geodesic_token
    # Health needs no token, but it is served over TLS now: the check trusts the CA and names
    # the certificate's host.
    healthcheck:
      test: ["CMD", "/usr/local/bin/geodesic", "health", "--server", "127.0.0.1:50051",
             "--deadline", "3", "--tls-ca", "/run/secrets/geodesic_tls_ca",
             "--tls-server-name", "geodesic"]

  cli:
    secrets: [geodesic_tls_ca, geodesic_token]
    environment:
      GEODESIC_TLS_CA: /run/secrets/geodesic_tls_ca
      GEODESIC_TOKEN_FILE: /run/secrets/geodesic_token
