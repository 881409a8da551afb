"""GeodesicClient: the geodesic.v1 service as Python calls returning dataclasses."""

from __future__ import annotations

import os
import threading
from typing import Callable, Iterable, List, Optional, Sequence, Tuple

import grpc
import numpy as np

from geodesic_client import channel as channel_lib
from geodesic_client._proto.geodesic.v1 import geodesic_pb2 as pb
from geodesic_client._proto.geodesic.v1 import geodesic_pb2_grpc as pb_grpc
from geodesic_client.datatypes import (
    BatchItem, BatchResult, MetricResult, MetricSpec, Progress, RobotInfo, RobotSpec,
    ShootResult, SolveOptions, SolveResult, TimeOptimal, metric_proto, robot_proto,
    solve_options_proto, time_optimal_proto)
from geodesic_client.errors import (CancelledError, ServerInternalError, UnavailableError,
                                    error_from_rpc)

__all__ = ["GeodesicClient", "DEFAULT_SERVER", "DEFAULT_TIMEOUT"]

DEFAULT_SERVER = "127.0.0.1:50051"
DEFAULT_TIMEOUT = 30.0  # seconds per call, as the CLI's --deadline
_CANCEL_POLL_SECONDS = 0.02

Vector = Sequence[float]


def _check_not_cancelled(event: Optional[threading.Event]) -> None:
    if event is not None and event.is_set():
        raise CancelledError(grpc.StatusCode.CANCELLED, "cancelled before the call was sent")


def _floats(values: Iterable[float]) -> List[float]:
    return [float(v) for v in np.ravel(np.asarray(values, dtype=float))]


def _sampling(samples: int, step: Optional[float], chain_points: bool = False) -> pb.Sampling:
    out = pb.Sampling(step=step) if step is not None else pb.Sampling(count=samples)
    out.include_chain_points = chain_points
    return out


def _time_scaling(duration: Optional[float], metric_speed: Optional[float],
                  time_optimal: Optional[TimeOptimal]) -> Optional[pb.TimeScaling]:
    given = [x is not None for x in (duration, metric_speed, time_optimal)]
    if sum(given) > 1:
        raise ValueError("duration, metric_speed and time_optimal are exclusive")
    if duration is not None:
        return pb.TimeScaling(duration=duration)
    if metric_speed is not None:
        return pb.TimeScaling(metric_speed=metric_speed)
    if time_optimal is not None:
        return pb.TimeScaling(time_optimal=time_optimal_proto(time_optimal))
    return None


def _limits(lower: Optional[Vector], upper: Optional[Vector]) -> Optional[pb.JointLimits]:
    if (lower is None) != (upper is None):
        raise ValueError("lower and upper go together (use ±inf for an unbounded joint)")
    if lower is None:
        return None
    return pb.JointLimits(lower=_floats(lower), upper=_floats(upper))


class _CancelWatch:
    """Cancels a call when `event` is set; stops watching once the call is done."""

    def __init__(self, call, event: Optional[threading.Event]):
        self._thread = None
        if event is None:
            return
        self._done = threading.Event()
        call.add_done_callback(lambda _: self._done.set())

        def watch():
            while not self._done.is_set():
                if event.wait(_CANCEL_POLL_SECONDS):
                    call.cancel()
                    return

        self._thread = threading.Thread(target=watch, name="geodesic-cancel", daemon=True)
        self._thread.start()

    def close(self):
        if self._thread is not None:
            self._done.set()
            self._thread.join()


class GeodesicClient:
    """A client of one geodesic_server, or of several (round-robin), over one gRPC channel.

    Args:
        server: "host:port"; "host:p1,host:p2,..." (requests spread round-robin over the list);
            or a gRPC URI such as "dns:///name:port" (every address the name resolves to).
        timeout: default deadline of each call, seconds (each method takes its own too).
        tls_ca: connect with TLS, trusting this CA (PEM file); default plaintext. Default from
            the environment variable GEODESIC_TLS_CA, as the CLI's --tls-ca.
        tls_cert, tls_key: client certificate and key (PEM) for mutual TLS
            (GEODESIC_TLS_CLIENT_CERT, GEODESIC_TLS_CLIENT_KEY).
        tls_server_name: name to check the server certificate against (default: the host).
        token: bearer token for a server started with --auth-token-file, sent as
            "authorization: Bearer <token>" (default: GEODESIC_TOKEN).
        token_file: read the token from this file, whitespace stripped; token wins
            (GEODESIC_TOKEN_FILE).

    Every call raises a :class:`geodesic_client.GeodesicError` subclass when the server answers
    with an error (with the offending fields in ``field_violations``), and ValueError for an
    argument the client itself cannot encode. A solver that does not converge is not an error:
    see the result's ``outcome``.

    Use as a context manager, or call :meth:`close`.
    """

    def __init__(self, server: str = DEFAULT_SERVER, *, timeout: float = DEFAULT_TIMEOUT,
                 tls_ca: Optional[str] = None, tls_cert: Optional[str] = None,
                 tls_key: Optional[str] = None, tls_server_name: Optional[str] = None,
                 token: Optional[str] = None, token_file: Optional[str] = None):
        env = os.environ.get
        self.server = server
        self.target = channel_lib.resolve_target(server)
        self.timeout = timeout
        self._channel = channel_lib.make_channel(
            self.target, tls_ca or env("GEODESIC_TLS_CA"),
            tls_cert or env("GEODESIC_TLS_CLIENT_CERT"), tls_key or env("GEODESIC_TLS_CLIENT_KEY"),
            tls_server_name)
        token = token or env("GEODESIC_TOKEN")
        token_file = token_file or env("GEODESIC_TOKEN_FILE")
        if not token and token_file:
            token = channel_lib.read_token_file(token_file)
        self._metadata: Tuple[Tuple[str, str], ...] = (
            (("authorization", "Bearer " + token),) if token else ())
        self._stub = pb_grpc.GeodesicServiceStub(self._channel)

    # -- lifetime -----------------------------------------------------------------------------

    def close(self) -> None:
        """Closes the channel; calls in flight are cancelled."""
        self._channel.close()

    def __enter__(self) -> "GeodesicClient":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def wait_ready(self, timeout: Optional[float] = None) -> None:
        """Waits until the channel is connected; UnavailableError after `timeout` seconds."""
        timeout = self.timeout if timeout is None else timeout
        try:
            grpc.channel_ready_future(self._channel).result(timeout=timeout)
        except grpc.FutureTimeoutError:
            raise UnavailableError(
                grpc.StatusCode.UNAVAILABLE,
                "server %s unreachable: not connected within %g s" % (self.server, timeout)
            ) from None

    # -- calls --------------------------------------------------------------------------------

    def _stream(self, method, request, timeout, cancel, on_message) -> None:
        """Runs a server-streaming call, handing each message to on_message.

        An exception raised by on_message (e.g. a progress callback) cancels the call and
        propagates unchanged."""
        _check_not_cancelled(cancel)
        call = method(request, timeout=self.timeout if timeout is None else timeout,
                      metadata=self._metadata)
        watch = _CancelWatch(call, cancel)
        try:
            for message in call:
                on_message(message)
        except grpc.RpcError as e:
            raise error_from_rpc(e) from None
        except BaseException:
            call.cancel()
            raise
        finally:
            watch.close()

    def _unary(self, method, request, timeout, cancel):
        _check_not_cancelled(cancel)
        future = method.future(request, timeout=self.timeout if timeout is None else timeout,
                               metadata=self._metadata)
        watch = _CancelWatch(future, cancel)
        try:
            return future.result()
        except grpc.RpcError as e:
            raise error_from_rpc(e) from None
        finally:
            watch.close()

    def shoot(self, robot: RobotSpec, metric: MetricSpec, q0: Vector, qd0: Vector, *,
              t_final: float = 1.0, samples: int = 101, step: Optional[float] = None,
              rtol: Optional[float] = None, atol: Optional[float] = None,
              max_steps: Optional[int] = None, min_rcond: Optional[float] = None,
              include_baseline: bool = False, duration: Optional[float] = None,
              metric_speed: Optional[float] = None, time_optimal: Optional[TimeOptimal] = None,
              batch_size: int = 0, chain_points: bool = False, timeout: Optional[float] = None,
              cancel: Optional[threading.Event] = None) -> ShootResult:
        """The initial-value geodesic from (q0, qd0) over [0, t_final] (the Shoot RPC).

        Args:
            robot: a built-in name ("planar2r", "planar3r", "ur5e", "ur5", "panda", "iiwa14"),
                a PlanarChain or a Urdf.
            metric: "arc-length", "kinetic", "combined" or "pose", or a Metric with weights.
            q0: start configuration, rad. qd0: start joint rates, rad/s.
            t_final: end of the time span, s. samples / step: equally spaced samples including
                both ends, or one every `step` seconds.
            rtol, atol, max_steps, min_rcond: integrator settings (None: server defaults 1e-10,
                1e-12, 1e6, 1e-10).
            include_baseline: also compute joint interpolation to the last sample.
            duration / metric_speed / time_optimal: retime the traced path (at most one).
            batch_size: samples per streamed message (0: server default).
            chain_points: also return every sample's chain points (trajectory.chain), which
                result.view() draws.
            timeout: deadline of the call, s (default: the client's).
            cancel: setting this event cancels the call (CancelledError).
        """
        request = pb.ShootRequest(
            robot=robot_proto(robot), metric=metric_proto(metric), q0=_floats(q0),
            qd0=_floats(qd0), t_final=t_final, sampling=_sampling(samples, step, chain_points),
            include_baseline=include_baseline, batch_size=batch_size)
        for name, value in (("rtol", rtol), ("atol", atol), ("max_steps", max_steps),
                            ("min_rcond", min_rcond)):
            if value is not None:
                setattr(request, name, value)
        scaling = _time_scaling(duration, metric_speed, time_optimal)
        if scaling is not None:
            request.time_scaling.CopyFrom(scaling)
        samples_out: List[pb.Sample] = []
        summary: List[pb.ShootSummary] = []

        def on_message(m: pb.ShootResponse):
            if m.HasField("samples"):
                samples_out.extend(m.samples.samples)
            elif m.HasField("summary"):
                summary.append(m.summary)

        self._stream(self._stub.Shoot, request, timeout, cancel, on_message)
        return ShootResult.build(samples_out, _last(summary, "Shoot"), request)

    def solve(self, robot: RobotSpec, metric: MetricSpec, q0: Vector, q1: Vector, *,
              nodes: int = 64, lower: Optional[Vector] = None, upper: Optional[Vector] = None,
              vias: Sequence[Tuple[int, Vector]] = (),
              initial_guess: Optional[Sequence[Vector]] = None,
              options: Optional[SolveOptions] = None, samples: int = 101,
              step: Optional[float] = None, duration: Optional[float] = None,
              metric_speed: Optional[float] = None, time_optimal: Optional[TimeOptimal] = None,
              progress: Optional[Callable[[Progress], None]] = None, batch_size: int = 0,
              chain_points: bool = False, timeout: Optional[float] = None,
              cancel: Optional[threading.Event] = None) -> SolveResult:
        """The two-point geodesic from q0 to q1 (the SolveTwoPoint RPC).

        Args:
            robot, metric: as in :meth:`shoot`.
            q0, q1: start and goal configurations, rad (periodic joints: q1 modulo 2π).
            nodes: N, segments of the discretization (nodes q_0..q_N), >= 2.
            lower, upper: joint bounds on every node, rad (both or neither; ±inf unbounded).
            vias: (node, q) pairs pinned at interior nodes 1..N-1.
            initial_guess: N + 1 configurations, first q0 and last q1.
            options: SolveOptions (tolerances, method, search); None: server defaults.
            samples / step: sampling of the time-scaled trajectory.
            duration / metric_speed / time_optimal: time scaling (default duration 1 s).
            progress: called with each Progress (one per Newton or Ipopt iteration) while the
                server iterates; raising from it cancels the call and propagates.
            batch_size, chain_points, timeout, cancel: as in :meth:`shoot`.
        """
        request = pb.SolveTwoPointRequest(
            robot=robot_proto(robot), metric=metric_proto(metric), q0=_floats(q0),
            q1=_floats(q1), nodes=nodes, options=solve_options_proto(options),
            sampling=_sampling(samples, step, chain_points),
            report_progress=progress is not None,
            batch_size=batch_size)
        limits = _limits(lower, upper)
        if limits is not None:
            request.limits.CopyFrom(limits)
        for node, q in vias:
            request.vias.add(node=node, q=_floats(q))
        for q in initial_guess or ():
            request.initial_guess.add(q=_floats(q))
        request.time_scaling.CopyFrom(
            _time_scaling(duration, metric_speed, time_optimal) or pb.TimeScaling(duration=1.0))
        samples_out: List[pb.Sample] = []
        summary: List[pb.TwoPointSummary] = []
        iterations: List[Progress] = []

        def on_message(m: pb.SolveTwoPointResponse):
            kind = m.WhichOneof("payload")
            if kind == "progress":
                iterations.append(Progress.from_proto(m.progress))
                progress(iterations[-1])
            elif kind == "samples":
                samples_out.extend(m.samples.samples)
            elif kind == "summary":
                summary.append(m.summary)

        self._stream(self._stub.SolveTwoPoint, request, timeout, cancel, on_message)
        return SolveResult.build(samples_out, _last(summary, "SolveTwoPoint"), iterations,
                                 request)

    def solve_batch(self, robot: RobotSpec, metric: MetricSpec,
                    configurations: Sequence[Vector], *,
                    pairs: Optional[Sequence[Tuple[int, int]]] = None, knn: int = 0,
                    first_item: int = 0, item_count: int = 0, nodes: int = 64,
                    lower: Optional[Vector] = None, upper: Optional[Vector] = None,
                    options: Optional[SolveOptions] = None, samples: Optional[int] = None,
                    step: Optional[float] = None, duration: Optional[float] = None,
                    metric_speed: Optional[float] = None,
                    time_optimal: Optional[TimeOptimal] = None,
                    on_items: Optional[Callable[[List[BatchItem], int, int], None]] = None,
                    batch_size: int = 0, timeout: Optional[float] = None,
                    cancel: Optional[threading.Event] = None) -> BatchResult:
        """Many two-point geodesics in one call (the SolveTwoPointBatch RPC), solved in parallel
        on the server's idle slots.

        Args:
            configurations: n configurations, rad; a bad one fails only the items using it.
            pairs: (i, j) items; None with knn == 0: every pair i < j (a distance matrix:
                see BatchResult.distance_matrix); knn > 0: each configuration to its knn
                nearest.
            first_item, item_count: a chunk of the item list (0: to the end).
            nodes, lower, upper, options: per item, as in :meth:`solve`.
            samples / step: sample each item's trajectory (None: lengths only);
            duration / metric_speed / time_optimal: its time scaling.
            on_items: called as items complete: (items, items_done, items_total).
            batch_size, chain_points, timeout, cancel: as in :meth:`shoot`. A cancelled or timed-out batch
                raises; the items that completed were handed to on_items.
        """
        configs = np.asarray(configurations, dtype=float)
        request = pb.SolveTwoPointBatchRequest(
            robot=robot_proto(robot), metric=metric_proto(metric), knn=knn,
            first_item=first_item, item_count=item_count, nodes=nodes,
            options=solve_options_proto(options), batch_size=batch_size)
        for q in configs:
            request.configurations.add(q=_floats(q))
        for i, j in pairs or ():
            request.pairs.add(i=i, j=j)
        limits = _limits(lower, upper)
        if limits is not None:
            request.limits.CopyFrom(limits)
        if samples is not None or step is not None:
            request.sampling.CopyFrom(_sampling(samples or 101, step))
        scaling = _time_scaling(duration, metric_speed, time_optimal)
        if scaling is not None:
            request.time_scaling.CopyFrom(scaling)
        items: List[BatchItem] = []
        summary: List[pb.BatchSummary] = []

        def on_message(m: pb.SolveTwoPointBatchResponse):
            if m.HasField("items"):
                new = [BatchItem.from_proto(b) for b in m.items.items]
                items.extend(new)
                if on_items is not None:
                    on_items(new, m.items.items_done, m.items.items_total)
            elif m.HasField("summary"):
                summary.append(m.summary)

        self._stream(self._stub.SolveTwoPointBatch, request, timeout, cancel, on_message)
        s = _last(summary, "SolveTwoPointBatch")
        items.sort(key=lambda item: item.index)
        return BatchResult(configs, items, s.items_converged, s.items_not_converged,
                           s.items_failed, s.max_parallelism, s.server_seconds)

    def metric(self, robot: RobotSpec, metric: MetricSpec, q: Vector, *,
               include_derivatives: bool = False, timeout: Optional[float] = None,
               cancel: Optional[threading.Event] = None) -> MetricResult:
        """g(q), its inverse and the Christoffel symbols at q (the EvaluateMetric RPC);
        include_derivatives also returns ∂g/∂q_k."""
        request = pb.EvaluateMetricRequest(robot=robot_proto(robot), metric=metric_proto(metric),
                                           q=_floats(q), include_derivatives=include_derivatives)
        return MetricResult.from_proto(
            self._unary(self._stub.EvaluateMetric, request, timeout, cancel))

    def robots(self, *, timeout: Optional[float] = None) -> List[RobotInfo]:
        """The built-in robots and their parameters (the ListRobots RPC)."""
        response = self._unary(self._stub.ListRobots, pb.ListRobotsRequest(), timeout, None)
        return [RobotInfo.from_proto(r) for r in response.robots]


def _last(summary: list, rpc: str):
    if not summary:  # an OK stream always ends with its summary
        raise ServerInternalError(grpc.StatusCode.INTERNAL,
                                  "%s stream ended without its summary" % rpc)
    return summary[-1]
