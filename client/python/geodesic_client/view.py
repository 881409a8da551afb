"""The 3-D view of an answer: one self-contained HTML page (three.js inlined, no network).

The same page as the CLI's ``geodesic shoot|solve --view FILE.html``: both fill the template
``view_assets/page.html`` with the page's JSON (schema "geodesic.view/1", described at the top of
``view_assets/viewer.js``), the vendored three.js and ``viewer.js``. The CLI embeds these very
files at build time; this module reads them from the installed package.

Use ``ShootResult.view(path)`` / ``SolveResult.view(path)`` (asked with ``chain_points=True``),
or :func:`page_data` and :func:`write_page` for a trajectory of your own.
"""

from __future__ import annotations

import json
import math
import os
from typing import Any, Dict, Optional, Sequence

import numpy as np
from google.protobuf import json_format

from geodesic_client._proto.geodesic.v1 import geodesic_pb2 as pb

__all__ = ["page_data", "shoot_page_data", "solve_page_data", "render_page", "write_page",
           "SCHEMA"]

SCHEMA = "geodesic.view/1"
ASSETS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "view_assets")
THREE_JS = os.path.join("third_party", "three", "three.module.min.js")
# The template's markers, each filled once, in this order.
MARKERS = ("@@GEODESIC_VIEW_DATA@@", "@@GEODESIC_VIEW_THREE@@", "@@GEODESIC_VIEW_SCRIPT@@")

_METRIC_KINDS = {
    pb.METRIC_KIND_ARC_LENGTH: "arc-length",
    pb.METRIC_KIND_KINETIC: "kinetic",
    pb.METRIC_KIND_COMBINED: "combined",
    pb.METRIC_KIND_POSE: "pose",
}


def _number(v) -> Optional[float]:
    v = float(v)
    return v if math.isfinite(v) else None


def _rows(a: np.ndarray) -> list:
    """Nested lists of floats (None for a non-finite entry) of an array of any rank."""
    a = np.asarray(a, dtype=float)
    if a.ndim == 0:
        return _number(a)
    return [_rows(x) if a.ndim > 1 else _number(x) for x in a]


def _message(m) -> Optional[Dict[str, Any]]:
    if m is None:
        return None
    return json_format.MessageToDict(m, preserving_proto_field_name=True)


def metric_data(metric: pb.Metric) -> Dict[str, Any]:
    """The page's metric: {kind, c, d, rho} of the request's Metric."""
    return {"kind": _METRIC_KINDS.get(metric.kind, ""), "c": _number(metric.c),
            "d": _number(metric.d), "rho": _number(metric.rho)}


def page_data(trajectory, *, kind: str, robot: str, metric: pb.Metric, outcome: str = "",
              length: Optional[float] = None, duration: Optional[float] = None,
              joints: Sequence = (), spatial: bool = True,
              baseline_ee: Optional[np.ndarray] = None, scene: Optional[pb.Scene] = None,
              geometry: Optional[pb.RobotGeometryInfo] = None,
              clearance: Optional[pb.Clearance] = None) -> Dict[str, Any]:
    """The page's JSON (schema "geodesic.view/1") as a dict.

    trajectory: a Trajectory with chain (n × points × 3) and optionally body_poses
    (n × bodies × 7: position, then the quaternion w, x, y, z). joints: (name, unit) pairs or
    Joint objects (unit "m" for prismatic joints). The scene, geometry and clearance are proto
    messages, written in protobuf's JSON mapping with the proto field names.
    """
    tr = trajectory
    n = len(tr.t)
    chain = tr.chain if tr.chain is not None else np.zeros((n, 0, 3))
    poses = tr.body_poses if tr.body_poses is not None else np.zeros((n, 0, 7))
    joint_list = []
    for j in joints:
        if isinstance(j, tuple):
            joint_list.append({"name": j[0], "unit": j[1]})
        else:
            joint_list.append({"name": j.name, "unit": "m" if j.type == "prismatic" else "rad"})
    return {
        "schema": SCHEMA,
        "answer": {"kind": kind, "robot": robot, "metric": metric_data(metric),
                   "outcome": outcome,
                   "length": None if length is None else _number(length),
                   "duration": None if duration is None else _number(duration)},
        "joints": joint_list,
        "spatial": bool(spatial),
        "samples": {
            "t": _rows(tr.t), "q": _rows(tr.q), "qd": _rows(tr.qd), "qdd": _rows(tr.qdd),
            "ee": _rows(tr.ee), "speed": _rows(tr.speed), "chain": _rows(chain),
            "body_poses": _rows(poses),
        },
        "baseline_ee": _rows(baseline_ee) if baseline_ee is not None else [],
        "scene": _message(scene),
        "geometry": _message(geometry),
        "clearance": _message(clearance),
    }


def _answer_data(result, kind: str, length: Optional[float], duration: float, scene, geometry,
                 clearance) -> Dict[str, Any]:
    tr = result.trajectory
    if tr.chain is None:
        raise ValueError("view: the samples carry no chain points; ask for them with "
                         "chain_points=True")
    metric = result.request.metric if result.request is not None else pb.Metric()
    return page_data(
        tr, kind=kind, robot=result.chain.robot, metric=metric, outcome=result.outcome,
        length=length, duration=duration, joints=result.chain.joints,
        spatial=bool(result.chain.base_link),
        baseline_ee=result.baseline.ee_path if result.baseline is not None else None,
        scene=scene, geometry=geometry, clearance=clearance)


def shoot_page_data(result, scene=None, geometry=None, clearance=None) -> Dict[str, Any]:
    """The page's JSON of a ShootResult: length = metric speed × t_reached (None once
    retimed), duration = t_reached or the time law's (as the CLI's shoot --view)."""
    s = result.summary
    retimed = bool(s.time_law.law)
    length = None
    if not retimed and len(result.trajectory) > 0:
        length = float(np.sqrt(result.trajectory.speed_sq[0]) * s.t_reached)
    duration = s.time_law.duration if retimed else s.t_reached
    return _answer_data(result, "shoot", length, duration, scene, geometry, clearance)


def solve_page_data(result, scene=None, geometry=None, clearance=None) -> Dict[str, Any]:
    """The page's JSON of a SolveResult (as the CLI's solve --view)."""
    return _answer_data(result, "solve", result.length, result.duration, scene, geometry,
                        clearance)


def _asset(name: str) -> str:
    with open(os.path.join(ASSETS, name), encoding="utf-8") as f:
        return f.read()


def render_page(data: Dict[str, Any]) -> str:
    """The HTML page of `data` (page_data's dict)."""
    text = json.dumps(data, separators=(",", ":"), allow_nan=False, ensure_ascii=False)
    # "<" only occurs inside JSON strings, where \u003c means the same: no "</script>" inside.
    parts = (text.replace("<", "\\u003c"), _asset(THREE_JS), _asset("viewer.js"))
    template = _asset("page.html")
    out = []
    for marker, part in zip(MARKERS, parts):
        before, found, template = template.partition(marker)
        if not found or marker in template:
            raise RuntimeError("view_assets/page.html: marker %s missing or repeated" % marker)
        out += [before, part]
    return "".join(out + [template])


def write_page(path: str, data: Dict[str, Any]) -> str:
    """Writes render_page(data) to path; returns path."""
    with open(path, "w", encoding="utf-8") as f:
        f.write(render_page(data))
    return path
