"""Server-side errors as exceptions, one class per category of gRPC status code.

Every failed call raises a :class:`GeodesicError` subclass. The server puts a
``google.rpc.Status`` into the ``grpc-status-details-bin`` trailer; its
``google.rpc.BadRequest`` field violations (``field="q0[1]"``, ``description="is NaN"``) are
decoded into :attr:`GeodesicError.field_violations`, so a planner can tell which input was wrong
without parsing the message.
"""

from __future__ import annotations

import dataclasses
from typing import List, Optional, Tuple

import grpc

from geodesic_client._proto.google.rpc import error_details_pb2, status_pb2

__all__ = [
    "FieldViolation", "GeodesicError", "InvalidRequestError", "InvalidArgumentError",
    "OutOfRangeError", "FailedPreconditionError", "UnauthenticatedError", "TransientError",
    "ResourceExhaustedError", "UnavailableError", "CancelledError", "DeadlineExceededError",
    "ServerInternalError", "error_from_rpc",
]


@dataclasses.dataclass(frozen=True)
class FieldViolation:
    """One offending request field, named as the proto names it (e.g. ``"options.nodes"``)."""

    field: str
    description: str


class GeodesicError(Exception):
    """A call that ended with a non-OK gRPC status.

    Attributes:
        code: the ``grpc.StatusCode``.
        message: the server's status message.
        field_violations: the ``google.rpc.BadRequest`` violations (empty when none were sent).
        peer: the server address that answered, when known.
    """

    def __init__(self, code: grpc.StatusCode, message: str,
                 field_violations: Tuple[FieldViolation, ...] = (), peer: str = ""):
        self.code = code
        self.message = message
        self.field_violations = tuple(field_violations)
        self.peer = peer
        text = "%s: %s" % (code.name, message)
        for v in self.field_violations:
            text += "\n  field %s: %s" % (v.field, v.description)
        super().__init__(text)

    @property
    def fields(self) -> List[str]:
        """The names of the offending fields, in the server's order."""
        return [v.field for v in self.field_violations]


class InvalidRequestError(GeodesicError):
    """The request itself is wrong; retrying it unchanged never helps."""


class InvalidArgumentError(InvalidRequestError):
    """INVALID_ARGUMENT: malformed input or a per-request cap exceeded."""


class OutOfRangeError(InvalidRequestError):
    """OUT_OF_RANGE: a configuration outside the joint limits."""


class FailedPreconditionError(InvalidRequestError):
    """FAILED_PRECONDITION: well-formed input the math rejects (e.g. a singular metric)."""


class UnauthenticatedError(GeodesicError):
    """UNAUTHENTICATED or PERMISSION_DENIED: no token, or a wrong one."""


class TransientError(GeodesicError):
    """The server could not take the call now; retry with backoff (or on another replica)."""


class ResourceExhaustedError(TransientError):
    """RESOURCE_EXHAUSTED: the server or this client is at its cap of concurrent solves."""


class UnavailableError(TransientError):
    """UNAVAILABLE: the server is unreachable or shutting down."""


class CancelledError(GeodesicError):
    """CANCELLED: the call was cancelled (by this client's cancel event, or the server)."""


class DeadlineExceededError(GeodesicError):
    """DEADLINE_EXCEEDED: the call's timeout passed (or the server's write deadline)."""


class ServerInternalError(GeodesicError):
    """INTERNAL, UNKNOWN, UNIMPLEMENTED, DATA_LOSS: a bug or a version mismatch, not bad input."""


_CLASSES = {
    grpc.StatusCode.INVALID_ARGUMENT: InvalidArgumentError,
    grpc.StatusCode.OUT_OF_RANGE: OutOfRangeError,
    grpc.StatusCode.FAILED_PRECONDITION: FailedPreconditionError,
    grpc.StatusCode.UNAUTHENTICATED: UnauthenticatedError,
    grpc.StatusCode.PERMISSION_DENIED: UnauthenticatedError,
    grpc.StatusCode.RESOURCE_EXHAUSTED: ResourceExhaustedError,
    grpc.StatusCode.UNAVAILABLE: UnavailableError,
    grpc.StatusCode.CANCELLED: CancelledError,
    grpc.StatusCode.DEADLINE_EXCEEDED: DeadlineExceededError,
}


def _field_violations(trailing_metadata) -> Tuple[FieldViolation, ...]:
    details: Optional[bytes] = None
    for key, value in trailing_metadata or ():
        if key == "grpc-status-details-bin":
            details = value
    if not details:
        return ()
    status = status_pb2.Status.FromString(details)
    out = []
    for any_detail in status.details:
        bad = error_details_pb2.BadRequest()
        if any_detail.Unpack(bad):
            out.extend(FieldViolation(v.field, v.description) for v in bad.field_violations)
    return tuple(out)


def error_from_rpc(error: grpc.RpcError, peer: str = "") -> GeodesicError:
    """The :class:`GeodesicError` subclass for a ``grpc.RpcError`` raised by a stub call."""
    code = error.code() if hasattr(error, "code") else grpc.StatusCode.UNKNOWN
    message = error.details() if hasattr(error, "details") else str(error)
    metadata = error.trailing_metadata() if hasattr(error, "trailing_metadata") else None
    cls = _CLASSES.get(code, ServerInternalError)
    return cls(code, message or "", _field_violations(metadata), peer)
