"""Python client of the geodesic solver service (geodesic.v1).

    from geodesic_client import GeodesicClient
    with GeodesicClient("127.0.0.1:50051") as client:
        shot = client.shoot("planar2r", "arc-length", q0=[0.5236, 2.0944], qd0=[1, 1])
        print(shot.trajectory.q[-1], shot.trajectory.ee[-1])
        path = client.solve("planar2r", "kinetic", q0=[0.5, 1.0], q1=[1.5, 0.4])
        print(path.length, path.converged)

See GeodesicClient for the calls, geodesic_client.errors for the exceptions, and the README
(client/python/README.md) for TLS, tokens and several servers.
"""

from geodesic_client.client import DEFAULT_SERVER, DEFAULT_TIMEOUT, GeodesicClient
from geodesic_client.datatypes import (
    Baseline, BatchItem, BatchResult, Chain, ItemError, Joint, Metric, MetricResult,
    PlanarChain, Progress, RobotInfo, ShootResult, SolveOptions, SolveResult, TimeOptimal,
    Trajectory, Urdf)
from geodesic_client.errors import (
    CancelledError, DeadlineExceededError, FailedPreconditionError, FieldViolation,
    GeodesicError, InvalidArgumentError, InvalidRequestError, OutOfRangeError,
    ResourceExhaustedError, ServerInternalError, TransientError, UnauthenticatedError,
    UnavailableError)
from geodesic_client._proto.geodesic.v1 import geodesic_pb2 as proto

__version__ = "1.0.0"

__all__ = [
    "GeodesicClient", "DEFAULT_SERVER", "DEFAULT_TIMEOUT", "proto",
    "Baseline", "BatchItem", "BatchResult", "Chain", "ItemError", "Joint", "Metric",
    "MetricResult", "PlanarChain", "Progress", "RobotInfo", "ShootResult", "SolveOptions",
    "SolveResult", "TimeOptimal", "Trajectory", "Urdf",
    "CancelledError", "DeadlineExceededError", "FailedPreconditionError", "FieldViolation",
    "GeodesicError", "InvalidArgumentError", "InvalidRequestError", "OutOfRangeError",
    "ResourceExhaustedError", "ServerInternalError", "TransientError", "UnauthenticatedError",
    "UnavailableError",
]
