"""The gRPC channel, as the ``geodesic`` CLI builds it (client/channel.cc).

- A target is ``host:port``; a comma-separated list ``host:p1,host:p2`` (one channel over all
  addresses, requests spread round-robin; host names resolved once here); or any gRPC target
  URI (``dns:///name:port``, ``ipv4:...``, ``unix:...``), passed through.
- TLS from PEM files (CA, and optionally a client certificate and key for mutual TLS), with an
  optional name to check the server certificate against.
- Round-robin load balancing and a retry policy for UNAVAILABLE and CANCELLED (every RPC of the
  service is read-only, so a retry on another replica is safe).
"""

from __future__ import annotations

import json
import socket
from typing import List, Optional, Tuple

import grpc

__all__ = ["resolve_target", "make_channel", "read_token_file"]

_SCHEMES = ("ipv4:", "ipv6:", "unix:", "dns:")

SERVICE_CONFIG = {
    "loadBalancingConfig": [{"round_robin": {}}],
    "methodConfig": [{
        "name": [{"service": "geodesic.v1.GeodesicService"}, {"service": "grpc.health.v1.Health"}],
        "retryPolicy": {
            "maxAttempts": 3,
            "initialBackoff": "0.05s",
            "maxBackoff": "0.5s",
            "backoffMultiplier": 2,
            "retryableStatusCodes": ["UNAVAILABLE", "CANCELLED"],
        },
    }],
}
MAX_RECEIVE_BYTES = 64 * 1024 * 1024


def _split_host_port(entry: str) -> Optional[Tuple[str, str]]:
    if entry.startswith("["):  # [v6]:port
        close = entry.find("]")
        if close < 0 or close + 1 >= len(entry) or entry[close + 1] != ":":
            return None
        return entry[1:close], entry[close + 2:]
    colon = entry.rfind(":")
    if colon <= 0 or entry.find(":") != colon:
        return None
    return entry[:colon], entry[colon + 1:]


def _is_port(port: str) -> bool:
    return port.isdigit() and len(port) <= 5 and 0 < int(port) < 65536


def _numeric(host: str) -> Tuple[int, str]:
    """(family, address) of host, preferring IPv4 as the CLI does."""
    infos = socket.getaddrinfo(host, None, type=socket.SOCK_STREAM)
    pick = next((i for i in infos if i[0] == socket.AF_INET), infos[0])
    return pick[0], pick[4][0]


def resolve_target(server: str) -> str:
    """Turns a server string into a gRPC target (see the module docstring).

    Raises ValueError naming the bad entry ("server: entry 1 ('x') is not host:port ...").
    """
    if not server:
        raise ValueError("server: is empty (expected host:port, a comma-separated list, "
                         "or dns:///host:port)")
    if ":" in server and ("://" in server or server.startswith(_SCHEMES)):
        return server
    entries = server.split(",")
    parsed: List[Tuple[str, str]] = []
    for i, entry in enumerate(entries):
        hp = _split_host_port(entry)
        if hp is None or not hp[0] or not _is_port(hp[1]):
            raise ValueError("server: entry %d ('%s') is not host:port with a port in "
                             "1..65535" % (i, entry))
        parsed.append(hp)
    if len(parsed) == 1:
        return server
    family, addresses = None, []
    for i, (host, port) in enumerate(parsed):
        try:
            fam, ip = _numeric(host)
        except OSError:
            raise ValueError("server: entry %d ('%s'): cannot resolve host '%s'"
                             % (i, entries[i], host)) from None
        if family is not None and fam != family:
            raise ValueError("server: entries mix IPv4 and IPv6 addresses; use one family "
                             "per list")
        family = fam
        addresses.append("[%s]:%s" % (ip, port) if fam == socket.AF_INET6 else ip + ":" + port)
    return ("ipv6:" if family == socket.AF_INET6 else "ipv4:") + ",".join(addresses)


def _read_bytes(path: str, what: str) -> bytes:
    try:
        with open(path, "rb") as f:
            return f.read()
    except OSError as e:
        raise ValueError("%s: cannot read %s (%s)" % (what, path, e.strerror)) from None


def read_token_file(path: str) -> str:
    """The bearer token in a file, surrounding whitespace dropped (as the CLI's --token-file)."""
    return _read_bytes(path, "token_file").decode().strip()


def make_channel(target: str, tls_ca: Optional[str] = None, tls_cert: Optional[str] = None,
                 tls_key: Optional[str] = None,
                 tls_server_name: Optional[str] = None) -> grpc.Channel:
    """A channel to a resolved target: TLS when tls_ca is given, else plaintext.

    Raises ValueError when a file cannot be read or the options do not go together.
    """
    options = [
        ("grpc.lb_policy_name", "round_robin"),
        ("grpc.service_config", json.dumps(SERVICE_CONFIG)),
        ("grpc.enable_retries", 1),
        ("grpc.max_receive_message_length", MAX_RECEIVE_BYTES),
    ]
    if not tls_ca:
        if tls_cert or tls_key or tls_server_name:
            raise ValueError("tls_cert, tls_key and tls_server_name need tls_ca")
        return grpc.insecure_channel(target, options=options)
    if bool(tls_cert) != bool(tls_key):
        raise ValueError("tls_cert and tls_key go together")
    credentials = grpc.ssl_channel_credentials(
        root_certificates=_read_bytes(tls_ca, "tls_ca"),
        private_key=_read_bytes(tls_key, "tls_key") if tls_key else None,
        certificate_chain=_read_bytes(tls_cert, "tls_cert") if tls_cert else None)
    if tls_server_name:
        options.append(("grpc.ssl_target_name_override", tls_server_name))
    return grpc.secure_channel(target, credentials, options=options)
