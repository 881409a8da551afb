"""Inputs and results of GeodesicClient as dataclasses with numpy arrays.

Units as in the API (proto/geodesic/v1/geodesic.proto): radians (metres for prismatic joints),
seconds, metres, kilograms. Arrays are float64; a trajectory's q, qd and qdd are
(samples × dof), ee is (samples × 3).
"""

from __future__ import annotations

import dataclasses
from typing import List, Optional, Sequence, Tuple, Union

import grpc
import numpy as np

from geodesic_client._proto.geodesic.v1 import geodesic_pb2 as pb

__all__ = [
    "PlanarChain", "Urdf", "RobotSpec", "Metric", "MetricSpec", "SolveOptions", "TimeOptimal", "Trajectory",
    "Baseline", "Joint", "Chain", "Progress", "ShootResult", "SolveResult", "ItemError",
    "BatchItem", "BatchResult", "MetricResult", "RobotInfo",
]

# --------------------------------------------------------------------------------------------
# Inputs
# --------------------------------------------------------------------------------------------


@dataclasses.dataclass
class PlanarChain:
    """A planar arm of revolute joints with a point mass at each link tip (the paper's model).

    lengths: link lengths, m; masses: tip masses, kg (default 1 each); lower/upper: optional
    joint limits, rad (both or neither; None means unbounded, periodic joints).
    """

    lengths: Sequence[float]
    masses: Optional[Sequence[float]] = None
    lower: Optional[Sequence[float]] = None
    upper: Optional[Sequence[float]] = None


@dataclasses.dataclass
class Urdf:
    """A robot from URDF text (``xml``) or a file (``path``), with its end-effector link."""

    end_effector_link: str
    xml: Optional[str] = None
    path: Optional[str] = None
    base_link: str = ""


RobotSpec = Union[str, PlanarChain, Urdf]


@dataclasses.dataclass
class Metric:
    """The metric on joint space.

    kind: "arc-length", "kinetic", "combined" or "pose" (underscores work too).
    c, d: weights of the arc-length and kinetic metrics in "combined" (default 1 each).
    rho: metres per radian of end-effector rotation in "pose" (default 1).
    armature: rotor inertia added to M's diagonal, one entry per joint (kg·m²).
    """

    kind: str
    c: Optional[float] = None
    d: Optional[float] = None
    rho: Optional[float] = None
    armature: Sequence[float] = ()


MetricSpec = Union[str, Metric]


@dataclasses.dataclass
class SolveOptions:
    """Two-point solver settings; None takes the server's default.

    tolerance: stationarity tolerance (1e-10); max_iterations (200); polish: Newton-shooting
    refinement (True); polish_tolerance: its endpoint residual target (1e-10); try_wraparound:
    also consider q1 + 2πk on periodic joints (True); method: "auto", "ipopt" or "newton";
    search: "local", "multi_start" (default) or "exhaustive"; search_seed (1).
    """

    tolerance: Optional[float] = None
    max_iterations: Optional[int] = None
    polish: Optional[bool] = None
    polish_tolerance: Optional[float] = None
    try_wraparound: Optional[bool] = None
    method: Optional[str] = None
    search: Optional[str] = None
    search_seed: Optional[int] = None


@dataclasses.dataclass
class TimeOptimal:
    """Time-optimal traversal within per-joint limits (TOPP-RA).

    max_velocity (rad/s; empty: the robot's URDF limits), max_acceleration (rad/s²; empty: the
    maker's figures where known), max_jerk (rad/s³; empty: none), start/end path speed (1/s,
    default rest to rest), grid_intervals (0: 1000).
    """

    max_velocity: Sequence[float] = ()
    max_acceleration: Sequence[float] = ()
    max_jerk: Sequence[float] = ()
    start_path_speed: float = 0.0
    end_path_speed: float = 0.0
    grid_intervals: int = 0


_METRIC_KINDS = {
    "arc-length": pb.METRIC_KIND_ARC_LENGTH,
    "kinetic": pb.METRIC_KIND_KINETIC,
    "combined": pb.METRIC_KIND_COMBINED,
    "pose": pb.METRIC_KIND_POSE,
}


def robot_proto(robot: RobotSpec) -> pb.Robot:
    """The proto Robot of a built-in name, a PlanarChain or a Urdf."""
    out = pb.Robot()
    if isinstance(robot, str):
        out.builtin_name = robot
    elif isinstance(robot, PlanarChain):
        out.planar.link_lengths.extend(robot.lengths)
        masses = robot.masses if robot.masses is not None else [1.0] * len(robot.lengths)
        out.planar.tip_masses.extend(masses)
        if (robot.lower is None) != (robot.upper is None):
            raise ValueError("PlanarChain: lower and upper go together")
        if robot.lower is not None:
            out.planar.limits.lower.extend(robot.lower)
            out.planar.limits.upper.extend(robot.upper)
    elif isinstance(robot, Urdf):
        if (robot.xml is None) == (robot.path is None):
            raise ValueError("Urdf: give exactly one of xml and path")
        if robot.path is not None:
            with open(robot.path) as f:
                out.urdf.urdf_xml = f.read()
        else:
            out.urdf.urdf_xml = robot.xml
        out.urdf.end_effector_link = robot.end_effector_link
        out.urdf.base_link = robot.base_link
    else:
        raise TypeError("robot: expected a built-in name, PlanarChain or Urdf, got %r" % (robot,))
    return out


def metric_proto(metric: MetricSpec) -> pb.Metric:
    """The proto Metric of a kind name or a Metric."""
    if isinstance(metric, str):
        metric = Metric(metric)
    kind = _METRIC_KINDS.get(metric.kind.replace("_", "-"))
    if kind is None:
        raise ValueError("metric: unknown kind %r (expected %s)"
                         % (metric.kind, ", ".join(_METRIC_KINDS)))
    out = pb.Metric(kind=kind)
    for name in ("c", "d", "rho"):
        value = getattr(metric, name)
        if value is not None:
            setattr(out, name, value)
    out.armature.extend(metric.armature)
    return out


def solve_options_proto(o: Optional[SolveOptions]) -> pb.TwoPointSolverOptions:
    out = pb.TwoPointSolverOptions()
    if o is None:
        return out
    for name in ("tolerance", "max_iterations", "polish", "polish_tolerance", "try_wraparound",
                 "search_seed"):
        value = getattr(o, name)
        if value is not None:
            setattr(out, name, value)
    if o.method is not None:
        out.method = _enum(pb.SolverMethod, "SOLVER_METHOD_", o.method, "method")
    if o.search is not None:
        out.search = _enum(pb.TwoPointSearch, "TWO_POINT_SEARCH_", o.search, "search")
    return out


def _enum(enum_type, prefix: str, name: str, what: str) -> int:
    try:
        return enum_type.Value(prefix + name.upper().replace("-", "_"))
    except ValueError:
        names = [n[len(prefix):].lower() for n in enum_type.keys()
                 if not n.endswith("UNSPECIFIED")]
        raise ValueError("%s: unknown value %r (expected %s)"
                         % (what, name, ", ".join(names))) from None


def time_optimal_proto(t: TimeOptimal) -> pb.TimeOptimal:
    return pb.TimeOptimal(
        max_velocity=list(t.max_velocity), max_acceleration=list(t.max_acceleration),
        max_jerk=list(t.max_jerk), start_path_speed=t.start_path_speed,
        end_path_speed=t.end_path_speed, grid_intervals=t.grid_intervals)


# --------------------------------------------------------------------------------------------
# Results
# --------------------------------------------------------------------------------------------


@dataclasses.dataclass
class Trajectory:
    """Sampled trajectory: t (n,), q, qd, qdd (n × dof), ee (n × 3, m), speed_sq (n,).

    chain (n × points × 3, m): the arm's stick figure at every sample (base, joint origins, end
    effector), when asked for (chain_points=True), else None. body_poses (n × bodies × 7): each
    body's position (m) and orientation quaternion (w, x, y, z) when the server sent them, else
    None.
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    ee: np.ndarray
    speed_sq: np.ndarray
    chain: Optional[np.ndarray] = None
    body_poses: Optional[np.ndarray] = None

    def __len__(self) -> int:
        return len(self.t)

    @property
    def speed(self) -> np.ndarray:
        """Metric speed √(q̇ᵀ g q̇), the CLI's ``speed`` column."""
        return np.sqrt(self.speed_sq)

    @staticmethod
    def from_samples(samples: Sequence[pb.Sample], dof: int = 0) -> "Trajectory":
        n = len(samples)
        dof = dof or (len(samples[0].q) if n else 0)

        def matrix(field: str) -> np.ndarray:
            rows = [getattr(s, field) for s in samples]
            if any(len(r) != dof for r in rows):  # qdd absent: NaN, as the CLI prints it
                return np.array([list(r) if len(r) == dof else [np.nan] * dof for r in rows],
                                dtype=float).reshape(n, dof)
            return np.array([list(r) for r in rows], dtype=float).reshape(n, dof)

        return Trajectory(
            t=np.array([s.t for s in samples], dtype=float),
            q=matrix("q"), qd=matrix("qd"), qdd=matrix("qdd"),
            ee=np.array([[s.ee.x, s.ee.y, s.ee.z] for s in samples], dtype=float).reshape(n, 3),
            speed_sq=np.array([s.speed_sq for s in samples], dtype=float),
            chain=_per_sample(samples, "chain_points", lambda p: (p.x, p.y, p.z)),
            body_poses=_per_sample(samples, "body_poses", _pose))


def _pose(p: pb.Pose) -> Tuple[float, ...]:
    """Position, then the orientation (w, x, y, z); an unset orientation is the identity."""
    r = p.orientation
    w = r.w if p.HasField("orientation") else 1.0
    return (p.position.x, p.position.y, p.position.z, w, r.x, r.y, r.z)


def _per_sample(samples, field: str, row) -> Optional[np.ndarray]:
    """(n × m × width) of a repeated message field that every sample fills, else None."""
    lists = [getattr(s, field) for s in samples]
    if not lists or any(len(x) == 0 or len(x) != len(lists[0]) for x in lists):
        return None
    return np.array([[row(p) for p in x] for x in lists], dtype=float)


@dataclasses.dataclass
class Baseline:
    """Joint interpolation between the same end points under the same metric (paper Fig. 3b)."""

    length: float
    energy: float
    path: np.ndarray     # (m × dof), rad
    ee_path: np.ndarray  # (m × 3), m

    @staticmethod
    def from_proto(b: pb.Baseline) -> Optional["Baseline"]:
        if not b.path:
            return None
        return Baseline(b.length, b.energy, np.array([list(c.q) for c in b.path], dtype=float),
                        np.array([[p.x, p.y, p.z] for p in b.ee_path], dtype=float))


@dataclasses.dataclass
class Joint:
    """One joint: name, type ("revolute", "continuous", "prismatic"), limits (rad or m;
    ±inf when unbounded), max_velocity/max_acceleration/max_jerk (inf when unknown)."""

    name: str
    type: str
    lower: float
    upper: float
    max_velocity: float
    max_acceleration: float
    max_jerk: float


@dataclasses.dataclass
class Chain:
    """What a robot resolved to: the joints of q in order, and the links of a URDF chain."""

    robot: str
    dof: int
    joints: List[Joint]
    base_link: str = ""
    end_effector_link: str = ""
    locked_joints: List[str] = dataclasses.field(default_factory=list)

    @property
    def joint_names(self) -> List[str]:
        return [j.name for j in self.joints]

    @staticmethod
    def from_proto(c: pb.ChainInfo) -> "Chain":
        joints = [Joint(j.name, pb.JointType.Name(j.type)[len("JOINT_TYPE_"):].lower(), j.lower,
                        j.upper, j.max_velocity, j.max_acceleration, j.max_jerk)
                  for j in c.joints]
        return Chain(c.robot, c.dof, joints, c.base_link, c.end_effector_link,
                     list(c.locked_joints))


@dataclasses.dataclass
class Progress:
    """One Newton or Ipopt iteration of a two-point solve (streamed while it iterates)."""

    iteration: int
    objective: float        # discrete curve energy
    inf_pr: float           # primal infeasibility (0 for Newton)
    inf_du: float           # dual infeasibility (Newton: gradient max-norm)
    elapsed_seconds: float  # since the server accepted the request

    @staticmethod
    def from_proto(p: pb.Progress) -> "Progress":
        return Progress(p.iteration, p.objective, p.inf_pr, p.inf_du, p.elapsed_seconds)


def _outcome(enum_type, value: int, prefix: str) -> str:
    return enum_type.Name(value)[len(prefix):]


@dataclasses.dataclass
class ShootResult:
    """An initial-value geodesic.

    outcome: "COMPLETED", "SINGULARITY", "STEP_LIMIT", "NUMERICAL_FAILURE", ...; t_reached: last
    trusted time, s; the integrator's step counts and timings; baseline (with
    include_baseline); chain; summary: the full proto ShootSummary (time law and all);
    request: the ShootRequest sent.
    """

    trajectory: Trajectory
    outcome: str
    message: str
    t_reached: float
    steps: int
    rejected_steps: int
    metric_evaluations: int
    solve_seconds: float
    server_seconds: float
    baseline: Optional[Baseline]
    chain: Chain
    summary: pb.ShootSummary
    request: Optional[pb.ShootRequest] = None

    @property
    def completed(self) -> bool:
        return self.outcome == "COMPLETED"

    def view(self, path: str, *, scene: Optional[pb.Scene] = None,
             geometry: Optional[pb.RobotGeometryInfo] = None,
             clearance: Optional[pb.Clearance] = None) -> str:
        """Writes the interactive 3-D view to path (one HTML file, the page of the CLI's
        ``shoot --view``); returns path. Needs chain points: shoot(..., chain_points=True)
        (and include_baseline=True for the baseline's trace). The scene's obstacles, the
        geometry's spheres (at the samples' body poses) and the clearance are drawn when given.
        """
        from geodesic_client import view
        return view.write_page(path, view.shoot_page_data(self, scene, geometry, clearance))

    @staticmethod
    def build(samples, s: pb.ShootSummary,
              request: Optional[pb.ShootRequest] = None) -> "ShootResult":
        return ShootResult(
            Trajectory.from_samples(samples, s.chain.dof),
            _outcome(pb.ShootOutcome, s.outcome, "SHOOT_OUTCOME_"), s.message, s.t_reached,
            s.steps, s.rejected_steps, s.metric_evaluations, s.solve_seconds, s.server_seconds,
            Baseline.from_proto(s.baseline), Chain.from_proto(s.chain), s, request)


@dataclasses.dataclass
class SolveResult:
    """A two-point geodesic.

    outcome: "CONVERGED", "ITERATION_LIMIT", "INFEASIBLE", "NUMERICAL_FAILURE", ...; length
    ∫√(q'ᵀgq')ds and energy ½∫q'ᵀgq'ds over s in [0, 1]; endpoint_residual (NaN when the polish
    did not run); v0 = dq/ds at s = 0; q1_target = q1 + 2πk with k = wrap; duration, s;
    progress: the iterations streamed (with report_progress); summary: the full proto
    TwoPointSummary (search report, timings, time law); request: the SolveTwoPointRequest sent.
    """

    trajectory: Trajectory
    outcome: str
    message: str
    solver: str
    solver_status: str
    iterations: int
    length: float
    energy: float
    endpoint_residual: float
    v0: np.ndarray
    q1_target: np.ndarray
    wrap: np.ndarray
    polished: bool
    polish_succeeded: bool
    constrained: bool
    duration: float
    nodes: int
    baseline: Optional[Baseline]
    chain: Chain
    progress: List[Progress]
    summary: pb.TwoPointSummary
    request: Optional[pb.SolveTwoPointRequest] = None

    @property
    def converged(self) -> bool:
        return self.outcome == "CONVERGED"

    def view(self, path: str, *, scene: Optional[pb.Scene] = None,
             geometry: Optional[pb.RobotGeometryInfo] = None,
             clearance: Optional[pb.Clearance] = None) -> str:
        """Writes the interactive 3-D view to path (the page of the CLI's ``solve --view``);
        returns path. Needs chain points: solve(..., chain_points=True). Scene, geometry and
        clearance as in ShootResult.view.
        """
        from geodesic_client import view
        return view.write_page(path, view.solve_page_data(self, scene, geometry, clearance))

    @staticmethod
    def build(samples, s: pb.TwoPointSummary, progress: List[Progress],
              request: Optional[pb.SolveTwoPointRequest] = None) -> "SolveResult":
        return SolveResult(
            Trajectory.from_samples(samples, s.chain.dof),
            _outcome(pb.TwoPointOutcome, s.outcome, "TWO_POINT_OUTCOME_"), s.message, s.solver,
            s.solver_status, s.iterations, s.length, s.energy, s.endpoint_residual,
            np.array(s.v0, dtype=float), np.array(s.q1_target, dtype=float),
            np.array(s.wrap, dtype=np.int64), s.polished, s.polish_succeeded, s.constrained,
            s.duration, s.nodes, Baseline.from_proto(s.baseline), Chain.from_proto(s.chain),
            progress, s, request)


@dataclasses.dataclass
class ItemError:
    """Why a batch item failed before solving: the gRPC code (name), field and message."""

    code: str
    field: str
    message: str


@dataclasses.dataclass
class BatchItem:
    """One item of a batch: from configurations[i] to configurations[j].

    Either error is set (and the rest is empty), or outcome, length, energy, v0, wrap and
    endpoint_residual (NaN when the polish did not run) are; trajectory only with samples.
    """

    index: int
    i: int
    j: int
    error: Optional[ItemError]
    outcome: str
    message: str
    length: float
    energy: float
    v0: np.ndarray
    wrap: np.ndarray
    endpoint_residual: float
    iterations: int
    solve_seconds: float
    trajectory: Optional[Trajectory]
    duration: float

    @property
    def converged(self) -> bool:
        return self.error is None and self.outcome == "CONVERGED"

    @staticmethod
    def from_proto(b: pb.BatchItem) -> "BatchItem":
        error = None
        if b.HasField("error"):
            names = {c.value[0]: c.name for c in grpc.StatusCode}
            error = ItemError(names.get(b.error.code, str(b.error.code)), b.error.field,
                              b.error.message)
        return BatchItem(
            b.index, b.i, b.j, error,
            _outcome(pb.TwoPointOutcome, b.outcome, "TWO_POINT_OUTCOME_"), b.message, b.length,
            b.energy, np.array(b.v0, dtype=float), np.array(b.wrap, dtype=np.int64),
            b.endpoint_residual, b.iterations, b.solve_seconds,
            Trajectory.from_samples(b.samples) if b.samples else None, b.duration)


@dataclasses.dataclass
class BatchResult:
    """A SolveTwoPointBatch call: the items sorted by index, and the server's tallies."""

    configurations: np.ndarray  # (n × dof), as sent
    items: List[BatchItem]
    items_converged: int
    items_not_converged: int
    items_failed: int
    max_parallelism: int
    server_seconds: float

    def distance_matrix(self) -> np.ndarray:
        """Symmetric (n × n) matrix of geodesic lengths; 0 on the diagonal, NaN where an item
        failed, did not converge, or was not asked for."""
        n = len(self.configurations)
        out = np.full((n, n), np.nan)
        np.fill_diagonal(out, 0.0)
        for item in self.items:
            if item.converged:
                out[item.i, item.j] = out[item.j, item.i] = item.length
        return out


def _matrix(m: pb.Matrix) -> np.ndarray:
    return np.array(m.data, dtype=float).reshape(m.rows, m.cols)


@dataclasses.dataclass
class MetricResult:
    """The metric at one configuration.

    g, g_inv (dof × dof; g_inv empty when g is not positive definite); christoffel[i, j, k] =
    Γ^i_jk (dof³; empty when not definite); dg[k] = ∂g/∂q_k (with include_derivatives);
    end_effector (3,), m; chain_points (joints + 2) × 3: base, joint origins, end effector.
    """

    g: np.ndarray
    g_inv: np.ndarray
    christoffel: np.ndarray
    dg: np.ndarray
    positive_definite: bool
    message: str
    rcond: float
    end_effector: np.ndarray
    description: str
    chain: Chain
    chain_points: np.ndarray

    @staticmethod
    def from_proto(r: pb.EvaluateMetricResponse) -> "MetricResult":
        dof = r.g.rows
        stack = lambda ms: (np.array([_matrix(m) for m in ms]) if ms  # noqa: E731
                            else np.zeros((0, dof, dof)))
        return MetricResult(
            _matrix(r.g), _matrix(r.g_inv), stack(r.christoffel), stack(r.dg),
            r.positive_definite, r.message, r.rcond,
            np.array([r.end_effector.x, r.end_effector.y, r.end_effector.z]), r.description,
            Chain.from_proto(r.chain),
            np.array([[p.x, p.y, p.z] for p in r.chain_points], dtype=float).reshape(-1, 3))


@dataclasses.dataclass
class RobotInfo:
    """A built-in robot: name (for ``robot=``), description, dof, chain (joints and limits);
    planar arms also their link lengths (m) and tip masses (kg)."""

    name: str
    description: str
    dof: int
    chain: Chain
    link_lengths: Tuple[float, ...] = ()
    tip_masses: Tuple[float, ...] = ()

    @staticmethod
    def from_proto(r: pb.RobotInfo) -> "RobotInfo":
        return RobotInfo(r.name, r.description, r.dof, Chain.from_proto(r.chain),
                         tuple(r.planar.link_lengths), tuple(r.planar.tip_masses))
