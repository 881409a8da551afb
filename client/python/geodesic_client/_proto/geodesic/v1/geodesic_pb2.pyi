from google.protobuf.internal import containers as _containers
from google.protobuf.internal import enum_type_wrapper as _enum_type_wrapper
from google.protobuf import descriptor as _descriptor
from google.protobuf import message as _message
from typing import ClassVar as _ClassVar, Iterable as _Iterable, Mapping as _Mapping, Optional as _Optional, Union as _Union

BASELINE_KIND_ALL: BaselineKind
BASELINE_KIND_JOINT: BaselineKind
BASELINE_KIND_PINV: BaselineKind
BASELINE_KIND_UNSPECIFIED: BaselineKind
CONSTRAINT_KIND_ACCELERATION: ConstraintKind
CONSTRAINT_KIND_JERK: ConstraintKind
CONSTRAINT_KIND_NONE: ConstraintKind
CONSTRAINT_KIND_VELOCITY: ConstraintKind
DESCRIPTOR: _descriptor.FileDescriptor
JOINT_TYPE_CONTINUOUS: JointType
JOINT_TYPE_PRISMATIC: JointType
JOINT_TYPE_REVOLUTE: JointType
JOINT_TYPE_UNSPECIFIED: JointType
METRIC_KIND_ARC_LENGTH: MetricKind
METRIC_KIND_COMBINED: MetricKind
METRIC_KIND_KINETIC: MetricKind
METRIC_KIND_POSE: MetricKind
METRIC_KIND_UNSPECIFIED: MetricKind
PINV_BASELINE_OUTCOME_COMPLETED: PinvBaselineOutcome
PINV_BASELINE_OUTCOME_NUMERICAL_FAILURE: PinvBaselineOutcome
PINV_BASELINE_OUTCOME_SINGULAR: PinvBaselineOutcome
PINV_BASELINE_OUTCOME_STEP_LIMIT: PinvBaselineOutcome
PINV_BASELINE_OUTCOME_STOPPED: PinvBaselineOutcome
PINV_BASELINE_OUTCOME_UNSPECIFIED: PinvBaselineOutcome
SHOOT_OUTCOME_CANCELLED: ShootOutcome
SHOOT_OUTCOME_COMPLETED: ShootOutcome
SHOOT_OUTCOME_DEADLINE_EXCEEDED: ShootOutcome
SHOOT_OUTCOME_NUMERICAL_FAILURE: ShootOutcome
SHOOT_OUTCOME_SINGULARITY: ShootOutcome
SHOOT_OUTCOME_STEP_LIMIT: ShootOutcome
SHOOT_OUTCOME_UNSPECIFIED: ShootOutcome
SOLVER_METHOD_AUTO: SolverMethod
SOLVER_METHOD_IPOPT: SolverMethod
SOLVER_METHOD_NEWTON: SolverMethod
SOLVER_METHOD_UNSPECIFIED: SolverMethod
TIME_LAW_OUTCOME_INFEASIBLE_END_SPEED: TimeLawOutcome
TIME_LAW_OUTCOME_INFEASIBLE_START_SPEED: TimeLawOutcome
TIME_LAW_OUTCOME_JERK_LIMITED: TimeLawOutcome
TIME_LAW_OUTCOME_JERK_LIMIT_NOT_MET: TimeLawOutcome
TIME_LAW_OUTCOME_NOT_CONTROLLABLE: TimeLawOutcome
TIME_LAW_OUTCOME_OK: TimeLawOutcome
TIME_LAW_OUTCOME_UNSPECIFIED: TimeLawOutcome
TWO_POINT_OUTCOME_CANCELLED: TwoPointOutcome
TWO_POINT_OUTCOME_CONVERGED: TwoPointOutcome
TWO_POINT_OUTCOME_DEADLINE_EXCEEDED: TwoPointOutcome
TWO_POINT_OUTCOME_INFEASIBLE: TwoPointOutcome
TWO_POINT_OUTCOME_ITERATION_LIMIT: TwoPointOutcome
TWO_POINT_OUTCOME_NUMERICAL_FAILURE: TwoPointOutcome
TWO_POINT_OUTCOME_UNSPECIFIED: TwoPointOutcome
TWO_POINT_SEARCH_EXHAUSTIVE: TwoPointSearch
TWO_POINT_SEARCH_LOCAL: TwoPointSearch
TWO_POINT_SEARCH_MULTI_START: TwoPointSearch
TWO_POINT_SEARCH_UNSPECIFIED: TwoPointSearch

class ActiveConstraint(_message.Message):
    __slots__ = ["joint", "kind", "s0", "s1", "t0", "t1"]
    JOINT_FIELD_NUMBER: _ClassVar[int]
    KIND_FIELD_NUMBER: _ClassVar[int]
    S0_FIELD_NUMBER: _ClassVar[int]
    S1_FIELD_NUMBER: _ClassVar[int]
    T0_FIELD_NUMBER: _ClassVar[int]
    T1_FIELD_NUMBER: _ClassVar[int]
    joint: int
    kind: ConstraintKind
    s0: float
    s1: float
    t0: float
    t1: float
    def __init__(self, s0: _Optional[float] = ..., s1: _Optional[float] = ..., t0: _Optional[float] = ..., t1: _Optional[float] = ..., kind: _Optional[_Union[ConstraintKind, str]] = ..., joint: _Optional[int] = ...) -> None: ...

class AllowedContact(_message.Message):
    __slots__ = ["link", "obstacle_id", "other_link"]
    LINK_FIELD_NUMBER: _ClassVar[int]
    OBSTACLE_ID_FIELD_NUMBER: _ClassVar[int]
    OTHER_LINK_FIELD_NUMBER: _ClassVar[int]
    link: str
    obstacle_id: str
    other_link: str
    def __init__(self, link: _Optional[str] = ..., obstacle_id: _Optional[str] = ..., other_link: _Optional[str] = ...) -> None: ...

class Baseline(_message.Message):
    __slots__ = ["ee_path", "energy", "length", "path"]
    EE_PATH_FIELD_NUMBER: _ClassVar[int]
    ENERGY_FIELD_NUMBER: _ClassVar[int]
    LENGTH_FIELD_NUMBER: _ClassVar[int]
    PATH_FIELD_NUMBER: _ClassVar[int]
    ee_path: _containers.RepeatedCompositeFieldContainer[Point3]
    energy: float
    length: float
    path: _containers.RepeatedCompositeFieldContainer[Configuration]
    def __init__(self, length: _Optional[float] = ..., energy: _Optional[float] = ..., path: _Optional[_Iterable[_Union[Configuration, _Mapping]]] = ..., ee_path: _Optional[_Iterable[_Union[Point3, _Mapping]]] = ...) -> None: ...

class BatchItem(_message.Message):
    __slots__ = ["duration", "endpoint_residual", "energy", "error", "i", "index", "iterations", "j", "length", "message", "outcome", "polish_succeeded", "samples", "search", "solve_seconds", "time_law", "v0", "wrap"]
    DURATION_FIELD_NUMBER: _ClassVar[int]
    ENDPOINT_RESIDUAL_FIELD_NUMBER: _ClassVar[int]
    ENERGY_FIELD_NUMBER: _ClassVar[int]
    ERROR_FIELD_NUMBER: _ClassVar[int]
    INDEX_FIELD_NUMBER: _ClassVar[int]
    ITERATIONS_FIELD_NUMBER: _ClassVar[int]
    I_FIELD_NUMBER: _ClassVar[int]
    J_FIELD_NUMBER: _ClassVar[int]
    LENGTH_FIELD_NUMBER: _ClassVar[int]
    MESSAGE_FIELD_NUMBER: _ClassVar[int]
    OUTCOME_FIELD_NUMBER: _ClassVar[int]
    POLISH_SUCCEEDED_FIELD_NUMBER: _ClassVar[int]
    SAMPLES_FIELD_NUMBER: _ClassVar[int]
    SEARCH_FIELD_NUMBER: _ClassVar[int]
    SOLVE_SECONDS_FIELD_NUMBER: _ClassVar[int]
    TIME_LAW_FIELD_NUMBER: _ClassVar[int]
    V0_FIELD_NUMBER: _ClassVar[int]
    WRAP_FIELD_NUMBER: _ClassVar[int]
    duration: float
    endpoint_residual: float
    energy: float
    error: ItemError
    i: int
    index: int
    iterations: int
    j: int
    length: float
    message: str
    outcome: TwoPointOutcome
    polish_succeeded: bool
    samples: _containers.RepeatedCompositeFieldContainer[Sample]
    search: SearchReport
    solve_seconds: float
    time_law: TimeLaw
    v0: _containers.RepeatedScalarFieldContainer[float]
    wrap: _containers.RepeatedScalarFieldContainer[int]
    def __init__(self, index: _Optional[int] = ..., i: _Optional[int] = ..., j: _Optional[int] = ..., error: _Optional[_Union[ItemError, _Mapping]] = ..., outcome: _Optional[_Union[TwoPointOutcome, str]] = ..., message: _Optional[str] = ..., length: _Optional[float] = ..., energy: _Optional[float] = ..., v0: _Optional[_Iterable[float]] = ..., wrap: _Optional[_Iterable[int]] = ..., endpoint_residual: _Optional[float] = ..., polish_succeeded: bool = ..., iterations: _Optional[int] = ..., search: _Optional[_Union[SearchReport, _Mapping]] = ..., samples: _Optional[_Iterable[_Union[Sample, _Mapping]]] = ..., duration: _Optional[float] = ..., solve_seconds: _Optional[float] = ..., time_law: _Optional[_Union[TimeLaw, _Mapping]] = ...) -> None: ...

class BatchItems(_message.Message):
    __slots__ = ["items", "items_done", "items_total"]
    ITEMS_DONE_FIELD_NUMBER: _ClassVar[int]
    ITEMS_FIELD_NUMBER: _ClassVar[int]
    ITEMS_TOTAL_FIELD_NUMBER: _ClassVar[int]
    items: _containers.RepeatedCompositeFieldContainer[BatchItem]
    items_done: int
    items_total: int
    def __init__(self, items: _Optional[_Iterable[_Union[BatchItem, _Mapping]]] = ..., items_done: _Optional[int] = ..., items_total: _Optional[int] = ...) -> None: ...

class BatchSummary(_message.Message):
    __slots__ = ["items_converged", "items_failed", "items_not_converged", "items_total", "max_parallelism", "server_seconds"]
    ITEMS_CONVERGED_FIELD_NUMBER: _ClassVar[int]
    ITEMS_FAILED_FIELD_NUMBER: _ClassVar[int]
    ITEMS_NOT_CONVERGED_FIELD_NUMBER: _ClassVar[int]
    ITEMS_TOTAL_FIELD_NUMBER: _ClassVar[int]
    MAX_PARALLELISM_FIELD_NUMBER: _ClassVar[int]
    SERVER_SECONDS_FIELD_NUMBER: _ClassVar[int]
    items_converged: int
    items_failed: int
    items_not_converged: int
    items_total: int
    max_parallelism: int
    server_seconds: float
    def __init__(self, items_total: _Optional[int] = ..., items_converged: _Optional[int] = ..., items_not_converged: _Optional[int] = ..., items_failed: _Optional[int] = ..., max_parallelism: _Optional[int] = ..., server_seconds: _Optional[float] = ...) -> None: ...

class BoxShape(_message.Message):
    __slots__ = ["center", "half_extents", "orientation"]
    CENTER_FIELD_NUMBER: _ClassVar[int]
    HALF_EXTENTS_FIELD_NUMBER: _ClassVar[int]
    ORIENTATION_FIELD_NUMBER: _ClassVar[int]
    center: Point3
    half_extents: _containers.RepeatedScalarFieldContainer[float]
    orientation: Quaternion
    def __init__(self, center: _Optional[_Union[Point3, _Mapping]] = ..., orientation: _Optional[_Union[Quaternion, _Mapping]] = ..., half_extents: _Optional[_Iterable[float]] = ...) -> None: ...

class CapsuleShape(_message.Message):
    __slots__ = ["a", "b", "radius"]
    A_FIELD_NUMBER: _ClassVar[int]
    B_FIELD_NUMBER: _ClassVar[int]
    RADIUS_FIELD_NUMBER: _ClassVar[int]
    a: Point3
    b: Point3
    radius: float
    def __init__(self, a: _Optional[_Union[Point3, _Mapping]] = ..., b: _Optional[_Union[Point3, _Mapping]] = ..., radius: _Optional[float] = ...) -> None: ...

class ChainInfo(_message.Message):
    __slots__ = ["base_link", "dof", "end_effector_link", "joints", "locked_joints", "robot"]
    BASE_LINK_FIELD_NUMBER: _ClassVar[int]
    DOF_FIELD_NUMBER: _ClassVar[int]
    END_EFFECTOR_LINK_FIELD_NUMBER: _ClassVar[int]
    JOINTS_FIELD_NUMBER: _ClassVar[int]
    LOCKED_JOINTS_FIELD_NUMBER: _ClassVar[int]
    ROBOT_FIELD_NUMBER: _ClassVar[int]
    base_link: str
    dof: int
    end_effector_link: str
    joints: _containers.RepeatedCompositeFieldContainer[Joint]
    locked_joints: _containers.RepeatedScalarFieldContainer[str]
    robot: str
    def __init__(self, robot: _Optional[str] = ..., dof: _Optional[int] = ..., joints: _Optional[_Iterable[_Union[Joint, _Mapping]]] = ..., base_link: _Optional[str] = ..., end_effector_link: _Optional[str] = ..., locked_joints: _Optional[_Iterable[str]] = ...) -> None: ...

class Clearance(_message.Message):
    __slots__ = ["configurations_checked", "link", "margin", "margin_holds", "max_sphere_step", "min_distance", "obstacle_id", "other_link", "other_point", "other_sphere", "point", "s", "sphere", "t"]
    CONFIGURATIONS_CHECKED_FIELD_NUMBER: _ClassVar[int]
    LINK_FIELD_NUMBER: _ClassVar[int]
    MARGIN_FIELD_NUMBER: _ClassVar[int]
    MARGIN_HOLDS_FIELD_NUMBER: _ClassVar[int]
    MAX_SPHERE_STEP_FIELD_NUMBER: _ClassVar[int]
    MIN_DISTANCE_FIELD_NUMBER: _ClassVar[int]
    OBSTACLE_ID_FIELD_NUMBER: _ClassVar[int]
    OTHER_LINK_FIELD_NUMBER: _ClassVar[int]
    OTHER_POINT_FIELD_NUMBER: _ClassVar[int]
    OTHER_SPHERE_FIELD_NUMBER: _ClassVar[int]
    POINT_FIELD_NUMBER: _ClassVar[int]
    SPHERE_FIELD_NUMBER: _ClassVar[int]
    S_FIELD_NUMBER: _ClassVar[int]
    T_FIELD_NUMBER: _ClassVar[int]
    configurations_checked: int
    link: str
    margin: float
    margin_holds: bool
    max_sphere_step: float
    min_distance: float
    obstacle_id: str
    other_link: str
    other_point: Point3
    other_sphere: int
    point: Point3
    s: float
    sphere: int
    t: float
    def __init__(self, min_distance: _Optional[float] = ..., t: _Optional[float] = ..., s: _Optional[float] = ..., link: _Optional[str] = ..., sphere: _Optional[int] = ..., obstacle_id: _Optional[str] = ..., other_link: _Optional[str] = ..., other_sphere: _Optional[int] = ..., point: _Optional[_Union[Point3, _Mapping]] = ..., other_point: _Optional[_Union[Point3, _Mapping]] = ..., margin: _Optional[float] = ..., margin_holds: bool = ..., configurations_checked: _Optional[int] = ..., max_sphere_step: _Optional[float] = ...) -> None: ...

class CollisionSphere(_message.Message):
    __slots__ = ["center", "link", "radius"]
    CENTER_FIELD_NUMBER: _ClassVar[int]
    LINK_FIELD_NUMBER: _ClassVar[int]
    RADIUS_FIELD_NUMBER: _ClassVar[int]
    center: Point3
    link: str
    radius: float
    def __init__(self, link: _Optional[str] = ..., center: _Optional[_Union[Point3, _Mapping]] = ..., radius: _Optional[float] = ...) -> None: ...

class Configuration(_message.Message):
    __slots__ = ["q"]
    Q_FIELD_NUMBER: _ClassVar[int]
    q: _containers.RepeatedScalarFieldContainer[float]
    def __init__(self, q: _Optional[_Iterable[float]] = ...) -> None: ...

class ConfigurationPair(_message.Message):
    __slots__ = ["i", "j"]
    I_FIELD_NUMBER: _ClassVar[int]
    J_FIELD_NUMBER: _ClassVar[int]
    i: int
    j: int
    def __init__(self, i: _Optional[int] = ..., j: _Optional[int] = ...) -> None: ...

class EvaluateMetricRequest(_message.Message):
    __slots__ = ["include_derivatives", "metric", "q", "robot"]
    INCLUDE_DERIVATIVES_FIELD_NUMBER: _ClassVar[int]
    METRIC_FIELD_NUMBER: _ClassVar[int]
    Q_FIELD_NUMBER: _ClassVar[int]
    ROBOT_FIELD_NUMBER: _ClassVar[int]
    include_derivatives: bool
    metric: Metric
    q: _containers.RepeatedScalarFieldContainer[float]
    robot: Robot
    def __init__(self, robot: _Optional[_Union[Robot, _Mapping]] = ..., metric: _Optional[_Union[Metric, _Mapping]] = ..., q: _Optional[_Iterable[float]] = ..., include_derivatives: bool = ...) -> None: ...

class EvaluateMetricResponse(_message.Message):
    __slots__ = ["chain", "chain_points", "christoffel", "description", "dg", "end_effector", "g", "g_inv", "message", "positive_definite", "rcond"]
    CHAIN_FIELD_NUMBER: _ClassVar[int]
    CHAIN_POINTS_FIELD_NUMBER: _ClassVar[int]
    CHRISTOFFEL_FIELD_NUMBER: _ClassVar[int]
    DESCRIPTION_FIELD_NUMBER: _ClassVar[int]
    DG_FIELD_NUMBER: _ClassVar[int]
    END_EFFECTOR_FIELD_NUMBER: _ClassVar[int]
    G_FIELD_NUMBER: _ClassVar[int]
    G_INV_FIELD_NUMBER: _ClassVar[int]
    MESSAGE_FIELD_NUMBER: _ClassVar[int]
    POSITIVE_DEFINITE_FIELD_NUMBER: _ClassVar[int]
    RCOND_FIELD_NUMBER: _ClassVar[int]
    chain: ChainInfo
    chain_points: _containers.RepeatedCompositeFieldContainer[Point3]
    christoffel: _containers.RepeatedCompositeFieldContainer[Matrix]
    description: str
    dg: _containers.RepeatedCompositeFieldContainer[Matrix]
    end_effector: Point3
    g: Matrix
    g_inv: Matrix
    message: str
    positive_definite: bool
    rcond: float
    def __init__(self, g: _Optional[_Union[Matrix, _Mapping]] = ..., g_inv: _Optional[_Union[Matrix, _Mapping]] = ..., christoffel: _Optional[_Iterable[_Union[Matrix, _Mapping]]] = ..., dg: _Optional[_Iterable[_Union[Matrix, _Mapping]]] = ..., positive_definite: bool = ..., message: _Optional[str] = ..., rcond: _Optional[float] = ..., end_effector: _Optional[_Union[Point3, _Mapping]] = ..., description: _Optional[str] = ..., chain: _Optional[_Union[ChainInfo, _Mapping]] = ..., chain_points: _Optional[_Iterable[_Union[Point3, _Mapping]]] = ...) -> None: ...

class FoundGeodesic(_message.Message):
    __slots__ = ["endpoint_residual", "length", "start", "v0", "verified", "wrap"]
    ENDPOINT_RESIDUAL_FIELD_NUMBER: _ClassVar[int]
    LENGTH_FIELD_NUMBER: _ClassVar[int]
    START_FIELD_NUMBER: _ClassVar[int]
    V0_FIELD_NUMBER: _ClassVar[int]
    VERIFIED_FIELD_NUMBER: _ClassVar[int]
    WRAP_FIELD_NUMBER: _ClassVar[int]
    endpoint_residual: float
    length: float
    start: str
    v0: _containers.RepeatedScalarFieldContainer[float]
    verified: bool
    wrap: _containers.RepeatedScalarFieldContainer[int]
    def __init__(self, length: _Optional[float] = ..., wrap: _Optional[_Iterable[int]] = ..., v0: _Optional[_Iterable[float]] = ..., verified: bool = ..., endpoint_residual: _Optional[float] = ..., start: _Optional[str] = ...) -> None: ...

class HalfSpaceShape(_message.Message):
    __slots__ = ["normal", "point"]
    NORMAL_FIELD_NUMBER: _ClassVar[int]
    POINT_FIELD_NUMBER: _ClassVar[int]
    normal: Point3
    point: Point3
    def __init__(self, point: _Optional[_Union[Point3, _Mapping]] = ..., normal: _Optional[_Union[Point3, _Mapping]] = ...) -> None: ...

class ItemError(_message.Message):
    __slots__ = ["code", "field", "message"]
    CODE_FIELD_NUMBER: _ClassVar[int]
    FIELD_FIELD_NUMBER: _ClassVar[int]
    MESSAGE_FIELD_NUMBER: _ClassVar[int]
    code: int
    field: str
    message: str
    def __init__(self, code: _Optional[int] = ..., field: _Optional[str] = ..., message: _Optional[str] = ...) -> None: ...

class Joint(_message.Message):
    __slots__ = ["lower", "max_acceleration", "max_jerk", "max_velocity", "name", "type", "upper"]
    LOWER_FIELD_NUMBER: _ClassVar[int]
    MAX_ACCELERATION_FIELD_NUMBER: _ClassVar[int]
    MAX_JERK_FIELD_NUMBER: _ClassVar[int]
    MAX_VELOCITY_FIELD_NUMBER: _ClassVar[int]
    NAME_FIELD_NUMBER: _ClassVar[int]
    TYPE_FIELD_NUMBER: _ClassVar[int]
    UPPER_FIELD_NUMBER: _ClassVar[int]
    lower: float
    max_acceleration: float
    max_jerk: float
    max_velocity: float
    name: str
    type: JointType
    upper: float
    def __init__(self, name: _Optional[str] = ..., type: _Optional[_Union[JointType, str]] = ..., lower: _Optional[float] = ..., upper: _Optional[float] = ..., max_velocity: _Optional[float] = ..., max_acceleration: _Optional[float] = ..., max_jerk: _Optional[float] = ...) -> None: ...

class JointLimits(_message.Message):
    __slots__ = ["lower", "upper"]
    LOWER_FIELD_NUMBER: _ClassVar[int]
    UPPER_FIELD_NUMBER: _ClassVar[int]
    lower: _containers.RepeatedScalarFieldContainer[float]
    upper: _containers.RepeatedScalarFieldContainer[float]
    def __init__(self, lower: _Optional[_Iterable[float]] = ..., upper: _Optional[_Iterable[float]] = ...) -> None: ...

class ListRobotsRequest(_message.Message):
    __slots__ = []
    def __init__(self) -> None: ...

class ListRobotsResponse(_message.Message):
    __slots__ = ["robots"]
    ROBOTS_FIELD_NUMBER: _ClassVar[int]
    robots: _containers.RepeatedCompositeFieldContainer[RobotInfo]
    def __init__(self, robots: _Optional[_Iterable[_Union[RobotInfo, _Mapping]]] = ...) -> None: ...

class Matrix(_message.Message):
    __slots__ = ["cols", "data", "rows"]
    COLS_FIELD_NUMBER: _ClassVar[int]
    DATA_FIELD_NUMBER: _ClassVar[int]
    ROWS_FIELD_NUMBER: _ClassVar[int]
    cols: int
    data: _containers.RepeatedScalarFieldContainer[float]
    rows: int
    def __init__(self, rows: _Optional[int] = ..., cols: _Optional[int] = ..., data: _Optional[_Iterable[float]] = ...) -> None: ...

class Metric(_message.Message):
    __slots__ = ["armature", "c", "d", "kind", "rho"]
    ARMATURE_FIELD_NUMBER: _ClassVar[int]
    C_FIELD_NUMBER: _ClassVar[int]
    D_FIELD_NUMBER: _ClassVar[int]
    KIND_FIELD_NUMBER: _ClassVar[int]
    RHO_FIELD_NUMBER: _ClassVar[int]
    armature: _containers.RepeatedScalarFieldContainer[float]
    c: float
    d: float
    kind: MetricKind
    rho: float
    def __init__(self, kind: _Optional[_Union[MetricKind, str]] = ..., c: _Optional[float] = ..., d: _Optional[float] = ..., rho: _Optional[float] = ..., armature: _Optional[_Iterable[float]] = ...) -> None: ...

class Obstacle(_message.Message):
    __slots__ = ["box", "capsule", "half_space", "id", "sphere"]
    BOX_FIELD_NUMBER: _ClassVar[int]
    CAPSULE_FIELD_NUMBER: _ClassVar[int]
    HALF_SPACE_FIELD_NUMBER: _ClassVar[int]
    ID_FIELD_NUMBER: _ClassVar[int]
    SPHERE_FIELD_NUMBER: _ClassVar[int]
    box: BoxShape
    capsule: CapsuleShape
    half_space: HalfSpaceShape
    id: str
    sphere: SphereShape
    def __init__(self, id: _Optional[str] = ..., sphere: _Optional[_Union[SphereShape, _Mapping]] = ..., box: _Optional[_Union[BoxShape, _Mapping]] = ..., capsule: _Optional[_Union[CapsuleShape, _Mapping]] = ..., half_space: _Optional[_Union[HalfSpaceShape, _Mapping]] = ...) -> None: ...

class PhasePlane(_message.Message):
    __slots__ = ["controllable_limit", "grid_s", "s", "sdot", "velocity_limit"]
    CONTROLLABLE_LIMIT_FIELD_NUMBER: _ClassVar[int]
    GRID_S_FIELD_NUMBER: _ClassVar[int]
    SDOT_FIELD_NUMBER: _ClassVar[int]
    S_FIELD_NUMBER: _ClassVar[int]
    VELOCITY_LIMIT_FIELD_NUMBER: _ClassVar[int]
    controllable_limit: _containers.RepeatedScalarFieldContainer[float]
    grid_s: _containers.RepeatedScalarFieldContainer[float]
    s: _containers.RepeatedScalarFieldContainer[float]
    sdot: _containers.RepeatedScalarFieldContainer[float]
    velocity_limit: _containers.RepeatedScalarFieldContainer[float]
    def __init__(self, s: _Optional[_Iterable[float]] = ..., sdot: _Optional[_Iterable[float]] = ..., grid_s: _Optional[_Iterable[float]] = ..., velocity_limit: _Optional[_Iterable[float]] = ..., controllable_limit: _Optional[_Iterable[float]] = ...) -> None: ...

class PinvBaseline(_message.Message):
    __slots__ = ["ee_path", "end_distance", "energy", "length", "max_line_error", "message", "outcome", "path", "s_reached", "steps"]
    EE_PATH_FIELD_NUMBER: _ClassVar[int]
    END_DISTANCE_FIELD_NUMBER: _ClassVar[int]
    ENERGY_FIELD_NUMBER: _ClassVar[int]
    LENGTH_FIELD_NUMBER: _ClassVar[int]
    MAX_LINE_ERROR_FIELD_NUMBER: _ClassVar[int]
    MESSAGE_FIELD_NUMBER: _ClassVar[int]
    OUTCOME_FIELD_NUMBER: _ClassVar[int]
    PATH_FIELD_NUMBER: _ClassVar[int]
    STEPS_FIELD_NUMBER: _ClassVar[int]
    S_REACHED_FIELD_NUMBER: _ClassVar[int]
    ee_path: _containers.RepeatedCompositeFieldContainer[Point3]
    end_distance: float
    energy: float
    length: float
    max_line_error: float
    message: str
    outcome: PinvBaselineOutcome
    path: _containers.RepeatedCompositeFieldContainer[Configuration]
    s_reached: float
    steps: int
    def __init__(self, outcome: _Optional[_Union[PinvBaselineOutcome, str]] = ..., message: _Optional[str] = ..., s_reached: _Optional[float] = ..., length: _Optional[float] = ..., energy: _Optional[float] = ..., end_distance: _Optional[float] = ..., max_line_error: _Optional[float] = ..., path: _Optional[_Iterable[_Union[Configuration, _Mapping]]] = ..., ee_path: _Optional[_Iterable[_Union[Point3, _Mapping]]] = ..., steps: _Optional[int] = ...) -> None: ...

class PlanarChain(_message.Message):
    __slots__ = ["limits", "link_lengths", "tip_masses"]
    LIMITS_FIELD_NUMBER: _ClassVar[int]
    LINK_LENGTHS_FIELD_NUMBER: _ClassVar[int]
    TIP_MASSES_FIELD_NUMBER: _ClassVar[int]
    limits: JointLimits
    link_lengths: _containers.RepeatedScalarFieldContainer[float]
    tip_masses: _containers.RepeatedScalarFieldContainer[float]
    def __init__(self, link_lengths: _Optional[_Iterable[float]] = ..., tip_masses: _Optional[_Iterable[float]] = ..., limits: _Optional[_Union[JointLimits, _Mapping]] = ...) -> None: ...

class Point3(_message.Message):
    __slots__ = ["x", "y", "z"]
    X_FIELD_NUMBER: _ClassVar[int]
    Y_FIELD_NUMBER: _ClassVar[int]
    Z_FIELD_NUMBER: _ClassVar[int]
    x: float
    y: float
    z: float
    def __init__(self, x: _Optional[float] = ..., y: _Optional[float] = ..., z: _Optional[float] = ...) -> None: ...

class Pose(_message.Message):
    __slots__ = ["orientation", "position"]
    ORIENTATION_FIELD_NUMBER: _ClassVar[int]
    POSITION_FIELD_NUMBER: _ClassVar[int]
    orientation: Quaternion
    position: Point3
    def __init__(self, position: _Optional[_Union[Point3, _Mapping]] = ..., orientation: _Optional[_Union[Quaternion, _Mapping]] = ...) -> None: ...

class Progress(_message.Message):
    __slots__ = ["elapsed_seconds", "inf_du", "inf_pr", "iteration", "objective"]
    ELAPSED_SECONDS_FIELD_NUMBER: _ClassVar[int]
    INF_DU_FIELD_NUMBER: _ClassVar[int]
    INF_PR_FIELD_NUMBER: _ClassVar[int]
    ITERATION_FIELD_NUMBER: _ClassVar[int]
    OBJECTIVE_FIELD_NUMBER: _ClassVar[int]
    elapsed_seconds: float
    inf_du: float
    inf_pr: float
    iteration: int
    objective: float
    def __init__(self, iteration: _Optional[int] = ..., objective: _Optional[float] = ..., inf_pr: _Optional[float] = ..., inf_du: _Optional[float] = ..., elapsed_seconds: _Optional[float] = ...) -> None: ...

class Quaternion(_message.Message):
    __slots__ = ["w", "x", "y", "z"]
    W_FIELD_NUMBER: _ClassVar[int]
    X_FIELD_NUMBER: _ClassVar[int]
    Y_FIELD_NUMBER: _ClassVar[int]
    Z_FIELD_NUMBER: _ClassVar[int]
    w: float
    x: float
    y: float
    z: float
    def __init__(self, w: _Optional[float] = ..., x: _Optional[float] = ..., y: _Optional[float] = ..., z: _Optional[float] = ...) -> None: ...

class Robot(_message.Message):
    __slots__ = ["builtin_name", "planar", "urdf"]
    BUILTIN_NAME_FIELD_NUMBER: _ClassVar[int]
    PLANAR_FIELD_NUMBER: _ClassVar[int]
    URDF_FIELD_NUMBER: _ClassVar[int]
    builtin_name: str
    planar: PlanarChain
    urdf: UrdfModel
    def __init__(self, builtin_name: _Optional[str] = ..., planar: _Optional[_Union[PlanarChain, _Mapping]] = ..., urdf: _Optional[_Union[UrdfModel, _Mapping]] = ...) -> None: ...

class RobotGeometry(_message.Message):
    __slots__ = ["planar_link_radii", "spheres"]
    PLANAR_LINK_RADII_FIELD_NUMBER: _ClassVar[int]
    SPHERES_FIELD_NUMBER: _ClassVar[int]
    planar_link_radii: _containers.RepeatedScalarFieldContainer[float]
    spheres: _containers.RepeatedCompositeFieldContainer[CollisionSphere]
    def __init__(self, spheres: _Optional[_Iterable[_Union[CollisionSphere, _Mapping]]] = ..., planar_link_radii: _Optional[_Iterable[float]] = ...) -> None: ...

class RobotGeometryInfo(_message.Message):
    __slots__ = ["allowed_body_pairs", "bodies", "self_collision", "spheres"]
    class BodyPair(_message.Message):
        __slots__ = ["a", "b"]
        A_FIELD_NUMBER: _ClassVar[int]
        B_FIELD_NUMBER: _ClassVar[int]
        a: int
        b: int
        def __init__(self, a: _Optional[int] = ..., b: _Optional[int] = ...) -> None: ...
    class Sphere(_message.Message):
        __slots__ = ["body", "center", "link", "radius"]
        BODY_FIELD_NUMBER: _ClassVar[int]
        CENTER_FIELD_NUMBER: _ClassVar[int]
        LINK_FIELD_NUMBER: _ClassVar[int]
        RADIUS_FIELD_NUMBER: _ClassVar[int]
        body: int
        center: Point3
        link: str
        radius: float
        def __init__(self, link: _Optional[str] = ..., body: _Optional[int] = ..., center: _Optional[_Union[Point3, _Mapping]] = ..., radius: _Optional[float] = ...) -> None: ...
    ALLOWED_BODY_PAIRS_FIELD_NUMBER: _ClassVar[int]
    BODIES_FIELD_NUMBER: _ClassVar[int]
    SELF_COLLISION_FIELD_NUMBER: _ClassVar[int]
    SPHERES_FIELD_NUMBER: _ClassVar[int]
    allowed_body_pairs: _containers.RepeatedCompositeFieldContainer[RobotGeometryInfo.BodyPair]
    bodies: _containers.RepeatedScalarFieldContainer[str]
    self_collision: bool
    spheres: _containers.RepeatedCompositeFieldContainer[RobotGeometryInfo.Sphere]
    def __init__(self, bodies: _Optional[_Iterable[str]] = ..., spheres: _Optional[_Iterable[_Union[RobotGeometryInfo.Sphere, _Mapping]]] = ..., allowed_body_pairs: _Optional[_Iterable[_Union[RobotGeometryInfo.BodyPair, _Mapping]]] = ..., self_collision: bool = ...) -> None: ...

class RobotInfo(_message.Message):
    __slots__ = ["chain", "description", "dof", "name", "planar"]
    CHAIN_FIELD_NUMBER: _ClassVar[int]
    DESCRIPTION_FIELD_NUMBER: _ClassVar[int]
    DOF_FIELD_NUMBER: _ClassVar[int]
    NAME_FIELD_NUMBER: _ClassVar[int]
    PLANAR_FIELD_NUMBER: _ClassVar[int]
    chain: ChainInfo
    description: str
    dof: int
    name: str
    planar: PlanarChain
    def __init__(self, name: _Optional[str] = ..., description: _Optional[str] = ..., dof: _Optional[int] = ..., planar: _Optional[_Union[PlanarChain, _Mapping]] = ..., chain: _Optional[_Union[ChainInfo, _Mapping]] = ...) -> None: ...

class Sample(_message.Message):
    __slots__ = ["body_poses", "chain_points", "ee", "q", "qd", "qdd", "speed_sq", "t"]
    BODY_POSES_FIELD_NUMBER: _ClassVar[int]
    CHAIN_POINTS_FIELD_NUMBER: _ClassVar[int]
    EE_FIELD_NUMBER: _ClassVar[int]
    QDD_FIELD_NUMBER: _ClassVar[int]
    QD_FIELD_NUMBER: _ClassVar[int]
    Q_FIELD_NUMBER: _ClassVar[int]
    SPEED_SQ_FIELD_NUMBER: _ClassVar[int]
    T_FIELD_NUMBER: _ClassVar[int]
    body_poses: _containers.RepeatedCompositeFieldContainer[Pose]
    chain_points: _containers.RepeatedCompositeFieldContainer[Point3]
    ee: Point3
    q: _containers.RepeatedScalarFieldContainer[float]
    qd: _containers.RepeatedScalarFieldContainer[float]
    qdd: _containers.RepeatedScalarFieldContainer[float]
    speed_sq: float
    t: float
    def __init__(self, t: _Optional[float] = ..., q: _Optional[_Iterable[float]] = ..., qd: _Optional[_Iterable[float]] = ..., qdd: _Optional[_Iterable[float]] = ..., ee: _Optional[_Union[Point3, _Mapping]] = ..., speed_sq: _Optional[float] = ..., chain_points: _Optional[_Iterable[_Union[Point3, _Mapping]]] = ..., body_poses: _Optional[_Iterable[_Union[Pose, _Mapping]]] = ...) -> None: ...

class SampleBatch(_message.Message):
    __slots__ = ["first_index", "samples"]
    FIRST_INDEX_FIELD_NUMBER: _ClassVar[int]
    SAMPLES_FIELD_NUMBER: _ClassVar[int]
    first_index: int
    samples: _containers.RepeatedCompositeFieldContainer[Sample]
    def __init__(self, first_index: _Optional[int] = ..., samples: _Optional[_Iterable[_Union[Sample, _Mapping]]] = ...) -> None: ...

class Sampling(_message.Message):
    __slots__ = ["count", "include_body_poses", "include_chain_points", "step"]
    COUNT_FIELD_NUMBER: _ClassVar[int]
    INCLUDE_BODY_POSES_FIELD_NUMBER: _ClassVar[int]
    INCLUDE_CHAIN_POINTS_FIELD_NUMBER: _ClassVar[int]
    STEP_FIELD_NUMBER: _ClassVar[int]
    count: int
    include_body_poses: bool
    include_chain_points: bool
    step: float
    def __init__(self, count: _Optional[int] = ..., step: _Optional[float] = ..., include_chain_points: bool = ..., include_body_poses: bool = ...) -> None: ...

class Scene(_message.Message):
    __slots__ = ["allowed", "disable_self_collision", "margin", "obstacles", "robot_geometry"]
    ALLOWED_FIELD_NUMBER: _ClassVar[int]
    DISABLE_SELF_COLLISION_FIELD_NUMBER: _ClassVar[int]
    MARGIN_FIELD_NUMBER: _ClassVar[int]
    OBSTACLES_FIELD_NUMBER: _ClassVar[int]
    ROBOT_GEOMETRY_FIELD_NUMBER: _ClassVar[int]
    allowed: _containers.RepeatedCompositeFieldContainer[AllowedContact]
    disable_self_collision: bool
    margin: float
    obstacles: _containers.RepeatedCompositeFieldContainer[Obstacle]
    robot_geometry: RobotGeometry
    def __init__(self, obstacles: _Optional[_Iterable[_Union[Obstacle, _Mapping]]] = ..., margin: _Optional[float] = ..., robot_geometry: _Optional[_Union[RobotGeometry, _Mapping]] = ..., disable_self_collision: bool = ..., allowed: _Optional[_Iterable[_Union[AllowedContact, _Mapping]]] = ...) -> None: ...

class SearchReport(_message.Message):
    __slots__ = ["bound_factor", "geodesics", "geodesics_found", "images_excluded", "images_searched", "missed_lower_bound", "mode", "note", "polished", "seed", "starts"]
    BOUND_FACTOR_FIELD_NUMBER: _ClassVar[int]
    GEODESICS_FIELD_NUMBER: _ClassVar[int]
    GEODESICS_FOUND_FIELD_NUMBER: _ClassVar[int]
    IMAGES_EXCLUDED_FIELD_NUMBER: _ClassVar[int]
    IMAGES_SEARCHED_FIELD_NUMBER: _ClassVar[int]
    MISSED_LOWER_BOUND_FIELD_NUMBER: _ClassVar[int]
    MODE_FIELD_NUMBER: _ClassVar[int]
    NOTE_FIELD_NUMBER: _ClassVar[int]
    POLISHED_FIELD_NUMBER: _ClassVar[int]
    SEED_FIELD_NUMBER: _ClassVar[int]
    STARTS_FIELD_NUMBER: _ClassVar[int]
    bound_factor: float
    geodesics: _containers.RepeatedCompositeFieldContainer[FoundGeodesic]
    geodesics_found: int
    images_excluded: int
    images_searched: int
    missed_lower_bound: float
    mode: TwoPointSearch
    note: str
    polished: int
    seed: int
    starts: int
    def __init__(self, mode: _Optional[_Union[TwoPointSearch, str]] = ..., seed: _Optional[int] = ..., starts: _Optional[int] = ..., polished: _Optional[int] = ..., images_searched: _Optional[int] = ..., images_excluded: _Optional[int] = ..., geodesics: _Optional[_Iterable[_Union[FoundGeodesic, _Mapping]]] = ..., geodesics_found: _Optional[int] = ..., missed_lower_bound: _Optional[float] = ..., bound_factor: _Optional[float] = ..., note: _Optional[str] = ...) -> None: ...

class ShootRequest(_message.Message):
    __slots__ = ["atol", "baseline_kind", "batch_size", "include_baseline", "max_steps", "metric", "min_rcond", "q0", "qd0", "robot", "rtol", "sampling", "t_final", "time_scaling"]
    ATOL_FIELD_NUMBER: _ClassVar[int]
    BASELINE_KIND_FIELD_NUMBER: _ClassVar[int]
    BATCH_SIZE_FIELD_NUMBER: _ClassVar[int]
    INCLUDE_BASELINE_FIELD_NUMBER: _ClassVar[int]
    MAX_STEPS_FIELD_NUMBER: _ClassVar[int]
    METRIC_FIELD_NUMBER: _ClassVar[int]
    MIN_RCOND_FIELD_NUMBER: _ClassVar[int]
    Q0_FIELD_NUMBER: _ClassVar[int]
    QD0_FIELD_NUMBER: _ClassVar[int]
    ROBOT_FIELD_NUMBER: _ClassVar[int]
    RTOL_FIELD_NUMBER: _ClassVar[int]
    SAMPLING_FIELD_NUMBER: _ClassVar[int]
    TIME_SCALING_FIELD_NUMBER: _ClassVar[int]
    T_FINAL_FIELD_NUMBER: _ClassVar[int]
    atol: float
    baseline_kind: BaselineKind
    batch_size: int
    include_baseline: bool
    max_steps: int
    metric: Metric
    min_rcond: float
    q0: _containers.RepeatedScalarFieldContainer[float]
    qd0: _containers.RepeatedScalarFieldContainer[float]
    robot: Robot
    rtol: float
    sampling: Sampling
    t_final: float
    time_scaling: TimeScaling
    def __init__(self, robot: _Optional[_Union[Robot, _Mapping]] = ..., metric: _Optional[_Union[Metric, _Mapping]] = ..., q0: _Optional[_Iterable[float]] = ..., qd0: _Optional[_Iterable[float]] = ..., t_final: _Optional[float] = ..., sampling: _Optional[_Union[Sampling, _Mapping]] = ..., rtol: _Optional[float] = ..., atol: _Optional[float] = ..., max_steps: _Optional[int] = ..., min_rcond: _Optional[float] = ..., batch_size: _Optional[int] = ..., include_baseline: bool = ..., time_scaling: _Optional[_Union[TimeScaling, _Mapping]] = ..., baseline_kind: _Optional[_Union[BaselineKind, str]] = ...) -> None: ...

class ShootResponse(_message.Message):
    __slots__ = ["samples", "summary"]
    SAMPLES_FIELD_NUMBER: _ClassVar[int]
    SUMMARY_FIELD_NUMBER: _ClassVar[int]
    samples: SampleBatch
    summary: ShootSummary
    def __init__(self, samples: _Optional[_Union[SampleBatch, _Mapping]] = ..., summary: _Optional[_Union[ShootSummary, _Mapping]] = ...) -> None: ...

class ShootSummary(_message.Message):
    __slots__ = ["baseline", "chain", "message", "metric_evaluations", "outcome", "pinv_baseline", "rejected_steps", "sample_count", "server_seconds", "solve_seconds", "steps", "t_reached", "time_law"]
    BASELINE_FIELD_NUMBER: _ClassVar[int]
    CHAIN_FIELD_NUMBER: _ClassVar[int]
    MESSAGE_FIELD_NUMBER: _ClassVar[int]
    METRIC_EVALUATIONS_FIELD_NUMBER: _ClassVar[int]
    OUTCOME_FIELD_NUMBER: _ClassVar[int]
    PINV_BASELINE_FIELD_NUMBER: _ClassVar[int]
    REJECTED_STEPS_FIELD_NUMBER: _ClassVar[int]
    SAMPLE_COUNT_FIELD_NUMBER: _ClassVar[int]
    SERVER_SECONDS_FIELD_NUMBER: _ClassVar[int]
    SOLVE_SECONDS_FIELD_NUMBER: _ClassVar[int]
    STEPS_FIELD_NUMBER: _ClassVar[int]
    TIME_LAW_FIELD_NUMBER: _ClassVar[int]
    T_REACHED_FIELD_NUMBER: _ClassVar[int]
    baseline: Baseline
    chain: ChainInfo
    message: str
    metric_evaluations: int
    outcome: ShootOutcome
    pinv_baseline: PinvBaseline
    rejected_steps: int
    sample_count: int
    server_seconds: float
    solve_seconds: float
    steps: int
    t_reached: float
    time_law: TimeLaw
    def __init__(self, outcome: _Optional[_Union[ShootOutcome, str]] = ..., message: _Optional[str] = ..., t_reached: _Optional[float] = ..., sample_count: _Optional[int] = ..., steps: _Optional[int] = ..., rejected_steps: _Optional[int] = ..., metric_evaluations: _Optional[int] = ..., solve_seconds: _Optional[float] = ..., server_seconds: _Optional[float] = ..., baseline: _Optional[_Union[Baseline, _Mapping]] = ..., chain: _Optional[_Union[ChainInfo, _Mapping]] = ..., time_law: _Optional[_Union[TimeLaw, _Mapping]] = ..., pinv_baseline: _Optional[_Union[PinvBaseline, _Mapping]] = ...) -> None: ...

class SolveTwoPointBatchRequest(_message.Message):
    __slots__ = ["batch_size", "configurations", "first_item", "item_count", "knn", "limits", "metric", "nodes", "options", "pairs", "robot", "sampling", "time_scaling"]
    BATCH_SIZE_FIELD_NUMBER: _ClassVar[int]
    CONFIGURATIONS_FIELD_NUMBER: _ClassVar[int]
    FIRST_ITEM_FIELD_NUMBER: _ClassVar[int]
    ITEM_COUNT_FIELD_NUMBER: _ClassVar[int]
    KNN_FIELD_NUMBER: _ClassVar[int]
    LIMITS_FIELD_NUMBER: _ClassVar[int]
    METRIC_FIELD_NUMBER: _ClassVar[int]
    NODES_FIELD_NUMBER: _ClassVar[int]
    OPTIONS_FIELD_NUMBER: _ClassVar[int]
    PAIRS_FIELD_NUMBER: _ClassVar[int]
    ROBOT_FIELD_NUMBER: _ClassVar[int]
    SAMPLING_FIELD_NUMBER: _ClassVar[int]
    TIME_SCALING_FIELD_NUMBER: _ClassVar[int]
    batch_size: int
    configurations: _containers.RepeatedCompositeFieldContainer[Configuration]
    first_item: int
    item_count: int
    knn: int
    limits: JointLimits
    metric: Metric
    nodes: int
    options: TwoPointSolverOptions
    pairs: _containers.RepeatedCompositeFieldContainer[ConfigurationPair]
    robot: Robot
    sampling: Sampling
    time_scaling: TimeScaling
    def __init__(self, robot: _Optional[_Union[Robot, _Mapping]] = ..., metric: _Optional[_Union[Metric, _Mapping]] = ..., configurations: _Optional[_Iterable[_Union[Configuration, _Mapping]]] = ..., pairs: _Optional[_Iterable[_Union[ConfigurationPair, _Mapping]]] = ..., knn: _Optional[int] = ..., first_item: _Optional[int] = ..., item_count: _Optional[int] = ..., nodes: _Optional[int] = ..., limits: _Optional[_Union[JointLimits, _Mapping]] = ..., options: _Optional[_Union[TwoPointSolverOptions, _Mapping]] = ..., time_scaling: _Optional[_Union[TimeScaling, _Mapping]] = ..., sampling: _Optional[_Union[Sampling, _Mapping]] = ..., batch_size: _Optional[int] = ...) -> None: ...

class SolveTwoPointBatchResponse(_message.Message):
    __slots__ = ["items", "summary"]
    ITEMS_FIELD_NUMBER: _ClassVar[int]
    SUMMARY_FIELD_NUMBER: _ClassVar[int]
    items: BatchItems
    summary: BatchSummary
    def __init__(self, items: _Optional[_Union[BatchItems, _Mapping]] = ..., summary: _Optional[_Union[BatchSummary, _Mapping]] = ...) -> None: ...

class SolveTwoPointRequest(_message.Message):
    __slots__ = ["baseline_kind", "batch_size", "initial_guess", "limits", "metric", "nodes", "options", "q0", "q1", "report_progress", "robot", "sampling", "time_scaling", "vias"]
    BASELINE_KIND_FIELD_NUMBER: _ClassVar[int]
    BATCH_SIZE_FIELD_NUMBER: _ClassVar[int]
    INITIAL_GUESS_FIELD_NUMBER: _ClassVar[int]
    LIMITS_FIELD_NUMBER: _ClassVar[int]
    METRIC_FIELD_NUMBER: _ClassVar[int]
    NODES_FIELD_NUMBER: _ClassVar[int]
    OPTIONS_FIELD_NUMBER: _ClassVar[int]
    Q0_FIELD_NUMBER: _ClassVar[int]
    Q1_FIELD_NUMBER: _ClassVar[int]
    REPORT_PROGRESS_FIELD_NUMBER: _ClassVar[int]
    ROBOT_FIELD_NUMBER: _ClassVar[int]
    SAMPLING_FIELD_NUMBER: _ClassVar[int]
    TIME_SCALING_FIELD_NUMBER: _ClassVar[int]
    VIAS_FIELD_NUMBER: _ClassVar[int]
    baseline_kind: BaselineKind
    batch_size: int
    initial_guess: _containers.RepeatedCompositeFieldContainer[Configuration]
    limits: JointLimits
    metric: Metric
    nodes: int
    options: TwoPointSolverOptions
    q0: _containers.RepeatedScalarFieldContainer[float]
    q1: _containers.RepeatedScalarFieldContainer[float]
    report_progress: bool
    robot: Robot
    sampling: Sampling
    time_scaling: TimeScaling
    vias: _containers.RepeatedCompositeFieldContainer[ViaPoint]
    def __init__(self, robot: _Optional[_Union[Robot, _Mapping]] = ..., metric: _Optional[_Union[Metric, _Mapping]] = ..., q0: _Optional[_Iterable[float]] = ..., q1: _Optional[_Iterable[float]] = ..., nodes: _Optional[int] = ..., limits: _Optional[_Union[JointLimits, _Mapping]] = ..., vias: _Optional[_Iterable[_Union[ViaPoint, _Mapping]]] = ..., initial_guess: _Optional[_Iterable[_Union[Configuration, _Mapping]]] = ..., options: _Optional[_Union[TwoPointSolverOptions, _Mapping]] = ..., sampling: _Optional[_Union[Sampling, _Mapping]] = ..., time_scaling: _Optional[_Union[TimeScaling, _Mapping]] = ..., report_progress: bool = ..., batch_size: _Optional[int] = ..., baseline_kind: _Optional[_Union[BaselineKind, str]] = ...) -> None: ...

class SolveTwoPointResponse(_message.Message):
    __slots__ = ["progress", "samples", "summary"]
    PROGRESS_FIELD_NUMBER: _ClassVar[int]
    SAMPLES_FIELD_NUMBER: _ClassVar[int]
    SUMMARY_FIELD_NUMBER: _ClassVar[int]
    progress: Progress
    samples: SampleBatch
    summary: TwoPointSummary
    def __init__(self, progress: _Optional[_Union[Progress, _Mapping]] = ..., samples: _Optional[_Union[SampleBatch, _Mapping]] = ..., summary: _Optional[_Union[TwoPointSummary, _Mapping]] = ...) -> None: ...

class SphereShape(_message.Message):
    __slots__ = ["center", "radius"]
    CENTER_FIELD_NUMBER: _ClassVar[int]
    RADIUS_FIELD_NUMBER: _ClassVar[int]
    center: Point3
    radius: float
    def __init__(self, center: _Optional[_Union[Point3, _Mapping]] = ..., radius: _Optional[float] = ...) -> None: ...

class TimeLaw(_message.Message):
    __slots__ = ["active", "duration", "grid_intervals", "jerk_slowdown", "law", "max_acceleration", "max_jerk", "max_velocity", "message", "optimal_duration", "outcome", "peak_acceleration_joint", "peak_acceleration_ratio", "peak_jerk_joint", "peak_jerk_ratio", "peak_velocity_joint", "peak_velocity_ratio", "phase_plane"]
    ACTIVE_FIELD_NUMBER: _ClassVar[int]
    DURATION_FIELD_NUMBER: _ClassVar[int]
    GRID_INTERVALS_FIELD_NUMBER: _ClassVar[int]
    JERK_SLOWDOWN_FIELD_NUMBER: _ClassVar[int]
    LAW_FIELD_NUMBER: _ClassVar[int]
    MAX_ACCELERATION_FIELD_NUMBER: _ClassVar[int]
    MAX_JERK_FIELD_NUMBER: _ClassVar[int]
    MAX_VELOCITY_FIELD_NUMBER: _ClassVar[int]
    MESSAGE_FIELD_NUMBER: _ClassVar[int]
    OPTIMAL_DURATION_FIELD_NUMBER: _ClassVar[int]
    OUTCOME_FIELD_NUMBER: _ClassVar[int]
    PEAK_ACCELERATION_JOINT_FIELD_NUMBER: _ClassVar[int]
    PEAK_ACCELERATION_RATIO_FIELD_NUMBER: _ClassVar[int]
    PEAK_JERK_JOINT_FIELD_NUMBER: _ClassVar[int]
    PEAK_JERK_RATIO_FIELD_NUMBER: _ClassVar[int]
    PEAK_VELOCITY_JOINT_FIELD_NUMBER: _ClassVar[int]
    PEAK_VELOCITY_RATIO_FIELD_NUMBER: _ClassVar[int]
    PHASE_PLANE_FIELD_NUMBER: _ClassVar[int]
    active: _containers.RepeatedCompositeFieldContainer[ActiveConstraint]
    duration: float
    grid_intervals: int
    jerk_slowdown: float
    law: str
    max_acceleration: _containers.RepeatedScalarFieldContainer[float]
    max_jerk: _containers.RepeatedScalarFieldContainer[float]
    max_velocity: _containers.RepeatedScalarFieldContainer[float]
    message: str
    optimal_duration: float
    outcome: TimeLawOutcome
    peak_acceleration_joint: int
    peak_acceleration_ratio: float
    peak_jerk_joint: int
    peak_jerk_ratio: float
    peak_velocity_joint: int
    peak_velocity_ratio: float
    phase_plane: PhasePlane
    def __init__(self, law: _Optional[str] = ..., outcome: _Optional[_Union[TimeLawOutcome, str]] = ..., message: _Optional[str] = ..., duration: _Optional[float] = ..., optimal_duration: _Optional[float] = ..., jerk_slowdown: _Optional[float] = ..., peak_velocity_ratio: _Optional[float] = ..., peak_acceleration_ratio: _Optional[float] = ..., peak_jerk_ratio: _Optional[float] = ..., peak_velocity_joint: _Optional[int] = ..., peak_acceleration_joint: _Optional[int] = ..., peak_jerk_joint: _Optional[int] = ..., active: _Optional[_Iterable[_Union[ActiveConstraint, _Mapping]]] = ..., grid_intervals: _Optional[int] = ..., max_velocity: _Optional[_Iterable[float]] = ..., max_acceleration: _Optional[_Iterable[float]] = ..., max_jerk: _Optional[_Iterable[float]] = ..., phase_plane: _Optional[_Union[PhasePlane, _Mapping]] = ...) -> None: ...

class TimeOptimal(_message.Message):
    __slots__ = ["end_path_speed", "grid_intervals", "include_phase_plane", "max_acceleration", "max_jerk", "max_velocity", "start_path_speed"]
    END_PATH_SPEED_FIELD_NUMBER: _ClassVar[int]
    GRID_INTERVALS_FIELD_NUMBER: _ClassVar[int]
    INCLUDE_PHASE_PLANE_FIELD_NUMBER: _ClassVar[int]
    MAX_ACCELERATION_FIELD_NUMBER: _ClassVar[int]
    MAX_JERK_FIELD_NUMBER: _ClassVar[int]
    MAX_VELOCITY_FIELD_NUMBER: _ClassVar[int]
    START_PATH_SPEED_FIELD_NUMBER: _ClassVar[int]
    end_path_speed: float
    grid_intervals: int
    include_phase_plane: bool
    max_acceleration: _containers.RepeatedScalarFieldContainer[float]
    max_jerk: _containers.RepeatedScalarFieldContainer[float]
    max_velocity: _containers.RepeatedScalarFieldContainer[float]
    start_path_speed: float
    def __init__(self, max_velocity: _Optional[_Iterable[float]] = ..., max_acceleration: _Optional[_Iterable[float]] = ..., max_jerk: _Optional[_Iterable[float]] = ..., start_path_speed: _Optional[float] = ..., end_path_speed: _Optional[float] = ..., grid_intervals: _Optional[int] = ..., include_phase_plane: bool = ...) -> None: ...

class TimeScaling(_message.Message):
    __slots__ = ["duration", "metric_speed", "time_optimal"]
    DURATION_FIELD_NUMBER: _ClassVar[int]
    METRIC_SPEED_FIELD_NUMBER: _ClassVar[int]
    TIME_OPTIMAL_FIELD_NUMBER: _ClassVar[int]
    duration: float
    metric_speed: float
    time_optimal: TimeOptimal
    def __init__(self, duration: _Optional[float] = ..., metric_speed: _Optional[float] = ..., time_optimal: _Optional[_Union[TimeOptimal, _Mapping]] = ...) -> None: ...

class TwoPointSolverOptions(_message.Message):
    __slots__ = ["max_iterations", "method", "polish", "polish_tolerance", "search", "search_seed", "tolerance", "try_wraparound"]
    MAX_ITERATIONS_FIELD_NUMBER: _ClassVar[int]
    METHOD_FIELD_NUMBER: _ClassVar[int]
    POLISH_FIELD_NUMBER: _ClassVar[int]
    POLISH_TOLERANCE_FIELD_NUMBER: _ClassVar[int]
    SEARCH_FIELD_NUMBER: _ClassVar[int]
    SEARCH_SEED_FIELD_NUMBER: _ClassVar[int]
    TOLERANCE_FIELD_NUMBER: _ClassVar[int]
    TRY_WRAPAROUND_FIELD_NUMBER: _ClassVar[int]
    max_iterations: int
    method: SolverMethod
    polish: bool
    polish_tolerance: float
    search: TwoPointSearch
    search_seed: int
    tolerance: float
    try_wraparound: bool
    def __init__(self, tolerance: _Optional[float] = ..., max_iterations: _Optional[int] = ..., polish: bool = ..., polish_tolerance: _Optional[float] = ..., try_wraparound: bool = ..., method: _Optional[_Union[SolverMethod, str]] = ..., search: _Optional[_Union[TwoPointSearch, str]] = ..., search_seed: _Optional[int] = ...) -> None: ...

class TwoPointSummary(_message.Message):
    __slots__ = ["baseline", "chain", "constrained", "discretization_error", "duration", "endpoint_residual", "energy", "iterations", "length", "message", "nodes", "outcome", "pinv_baseline", "polish_iterations", "polish_succeeded", "polished", "q1_target", "sample_count", "search", "solver", "solver_status", "time_law", "timings", "v0", "wrap"]
    BASELINE_FIELD_NUMBER: _ClassVar[int]
    CHAIN_FIELD_NUMBER: _ClassVar[int]
    CONSTRAINED_FIELD_NUMBER: _ClassVar[int]
    DISCRETIZATION_ERROR_FIELD_NUMBER: _ClassVar[int]
    DURATION_FIELD_NUMBER: _ClassVar[int]
    ENDPOINT_RESIDUAL_FIELD_NUMBER: _ClassVar[int]
    ENERGY_FIELD_NUMBER: _ClassVar[int]
    ITERATIONS_FIELD_NUMBER: _ClassVar[int]
    LENGTH_FIELD_NUMBER: _ClassVar[int]
    MESSAGE_FIELD_NUMBER: _ClassVar[int]
    NODES_FIELD_NUMBER: _ClassVar[int]
    OUTCOME_FIELD_NUMBER: _ClassVar[int]
    PINV_BASELINE_FIELD_NUMBER: _ClassVar[int]
    POLISHED_FIELD_NUMBER: _ClassVar[int]
    POLISH_ITERATIONS_FIELD_NUMBER: _ClassVar[int]
    POLISH_SUCCEEDED_FIELD_NUMBER: _ClassVar[int]
    Q1_TARGET_FIELD_NUMBER: _ClassVar[int]
    SAMPLE_COUNT_FIELD_NUMBER: _ClassVar[int]
    SEARCH_FIELD_NUMBER: _ClassVar[int]
    SOLVER_FIELD_NUMBER: _ClassVar[int]
    SOLVER_STATUS_FIELD_NUMBER: _ClassVar[int]
    TIME_LAW_FIELD_NUMBER: _ClassVar[int]
    TIMINGS_FIELD_NUMBER: _ClassVar[int]
    V0_FIELD_NUMBER: _ClassVar[int]
    WRAP_FIELD_NUMBER: _ClassVar[int]
    baseline: Baseline
    chain: ChainInfo
    constrained: bool
    discretization_error: float
    duration: float
    endpoint_residual: float
    energy: float
    iterations: int
    length: float
    message: str
    nodes: int
    outcome: TwoPointOutcome
    pinv_baseline: PinvBaseline
    polish_iterations: int
    polish_succeeded: bool
    polished: bool
    q1_target: _containers.RepeatedScalarFieldContainer[float]
    sample_count: int
    search: SearchReport
    solver: str
    solver_status: str
    time_law: TimeLaw
    timings: TwoPointTimings
    v0: _containers.RepeatedScalarFieldContainer[float]
    wrap: _containers.RepeatedScalarFieldContainer[int]
    def __init__(self, outcome: _Optional[_Union[TwoPointOutcome, str]] = ..., message: _Optional[str] = ..., solver_status: _Optional[str] = ..., iterations: _Optional[int] = ..., length: _Optional[float] = ..., energy: _Optional[float] = ..., endpoint_residual: _Optional[float] = ..., v0: _Optional[_Iterable[float]] = ..., q1_target: _Optional[_Iterable[float]] = ..., wrap: _Optional[_Iterable[int]] = ..., polished: bool = ..., polish_succeeded: bool = ..., polish_iterations: _Optional[int] = ..., constrained: bool = ..., discretization_error: _Optional[float] = ..., duration: _Optional[float] = ..., sample_count: _Optional[int] = ..., baseline: _Optional[_Union[Baseline, _Mapping]] = ..., timings: _Optional[_Union[TwoPointTimings, _Mapping]] = ..., nodes: _Optional[int] = ..., solver: _Optional[str] = ..., chain: _Optional[_Union[ChainInfo, _Mapping]] = ..., time_law: _Optional[_Union[TimeLaw, _Mapping]] = ..., search: _Optional[_Union[SearchReport, _Mapping]] = ..., pinv_baseline: _Optional[_Union[PinvBaseline, _Mapping]] = ...) -> None: ...

class TwoPointTimings(_message.Message):
    __slots__ = ["ipopt_seconds", "newton_seconds", "polish_seconds", "sampling_seconds", "server_seconds", "setup_seconds", "solve_seconds"]
    IPOPT_SECONDS_FIELD_NUMBER: _ClassVar[int]
    NEWTON_SECONDS_FIELD_NUMBER: _ClassVar[int]
    POLISH_SECONDS_FIELD_NUMBER: _ClassVar[int]
    SAMPLING_SECONDS_FIELD_NUMBER: _ClassVar[int]
    SERVER_SECONDS_FIELD_NUMBER: _ClassVar[int]
    SETUP_SECONDS_FIELD_NUMBER: _ClassVar[int]
    SOLVE_SECONDS_FIELD_NUMBER: _ClassVar[int]
    ipopt_seconds: float
    newton_seconds: float
    polish_seconds: float
    sampling_seconds: float
    server_seconds: float
    setup_seconds: float
    solve_seconds: float
    def __init__(self, setup_seconds: _Optional[float] = ..., ipopt_seconds: _Optional[float] = ..., newton_seconds: _Optional[float] = ..., polish_seconds: _Optional[float] = ..., solve_seconds: _Optional[float] = ..., sampling_seconds: _Optional[float] = ..., server_seconds: _Optional[float] = ...) -> None: ...

class UrdfModel(_message.Message):
    __slots__ = ["base_link", "end_effector_link", "urdf_xml"]
    BASE_LINK_FIELD_NUMBER: _ClassVar[int]
    END_EFFECTOR_LINK_FIELD_NUMBER: _ClassVar[int]
    URDF_XML_FIELD_NUMBER: _ClassVar[int]
    base_link: str
    end_effector_link: str
    urdf_xml: str
    def __init__(self, urdf_xml: _Optional[str] = ..., end_effector_link: _Optional[str] = ..., base_link: _Optional[str] = ...) -> None: ...

class ViaPoint(_message.Message):
    __slots__ = ["node", "q"]
    NODE_FIELD_NUMBER: _ClassVar[int]
    Q_FIELD_NUMBER: _ClassVar[int]
    node: int
    q: _containers.RepeatedScalarFieldContainer[float]
    def __init__(self, node: _Optional[int] = ..., q: _Optional[_Iterable[float]] = ...) -> None: ...

class MetricKind(int, metaclass=_enum_type_wrapper.EnumTypeWrapper):
    __slots__ = []

class JointType(int, metaclass=_enum_type_wrapper.EnumTypeWrapper):
    __slots__ = []

class BaselineKind(int, metaclass=_enum_type_wrapper.EnumTypeWrapper):
    __slots__ = []

class ShootOutcome(int, metaclass=_enum_type_wrapper.EnumTypeWrapper):
    __slots__ = []

class SolverMethod(int, metaclass=_enum_type_wrapper.EnumTypeWrapper):
    __slots__ = []

class TwoPointSearch(int, metaclass=_enum_type_wrapper.EnumTypeWrapper):
    __slots__ = []

class TimeLawOutcome(int, metaclass=_enum_type_wrapper.EnumTypeWrapper):
    __slots__ = []

class ConstraintKind(int, metaclass=_enum_type_wrapper.EnumTypeWrapper):
    __slots__ = []

class TwoPointOutcome(int, metaclass=_enum_type_wrapper.EnumTypeWrapper):
    __slots__ = []

class PinvBaselineOutcome(int, metaclass=_enum_type_wrapper.EnumTypeWrapper):
    __slots__ = []
