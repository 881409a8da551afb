#!/usr/bin/python3
"""Writes the seed corpus of fuzz_request: valid requests, each as one byte (0 Shoot,
1 SolveTwoPoint, 2 EvaluateMetric) followed by the serialized message.

Usage: make_corpus.py STUBS_DIR OUT_DIR   (STUBS_DIR: build/tests/server/py)
"""
import math
import os
import sys

sys.path.insert(0, sys.argv[1])
from geodesic.v1 import geodesic_pb2 as pb  # noqa: E402

out = sys.argv[2]
os.makedirs(out, exist_ok=True)
seeds = {}


def robot(r, name):
    r.builtin_name = name


def shoot(name, robot_name, kind, q0, qd0, t=1.0, **extra):
    m = pb.ShootRequest()
    robot(m.robot, robot_name)
    m.metric.kind = kind
    m.q0.extend(q0)
    m.qd0.extend(qd0)
    m.t_final = t
    m.sampling.count = 21
    for k, v in extra.items():
        setattr(m, k, v)
    seeds["shoot_" + name] = b"\x00" + m.SerializeToString()


def two_point(name, robot_name, kind, q0, q1, nodes=16, edit=None):
    m = pb.SolveTwoPointRequest()
    robot(m.robot, robot_name)
    m.metric.kind = kind
    m.q0.extend(q0)
    m.q1.extend(q1)
    m.nodes = nodes
    m.sampling.count = 11
    if edit:
        edit(m)
    seeds["two_point_" + name] = b"\x01" + m.SerializeToString()


def metric(name, robot_name, kind, q, derivatives=False):
    m = pb.EvaluateMetricRequest()
    robot(m.robot, robot_name)
    m.metric.kind = kind
    m.q.extend(q)
    m.include_derivatives = derivatives
    seeds["metric_" + name] = b"\x02" + m.SerializeToString()


K, A, C = pb.METRIC_KIND_KINETIC, pb.METRIC_KIND_ARC_LENGTH, pb.METRIC_KIND_COMBINED
p6, p23 = math.pi / 6, 2 * math.pi / 3
shoot("paper_a", "planar2r", A, [p6, p23], [1, 1])
shoot("paper_b", "planar2r", K, [p6, p23], [1, 1], include_baseline=True)
shoot("paper_c", "planar3r", C, [0, 0, 0], [1, 1, 1], t=0.25)
shoot("tolerances", "planar2r", K, [0.3, 1.2], [0.5, -0.2], rtol=1e-6, atol=1e-9, max_steps=500)
shoot("panda", "panda", K, [0, -0.5, 0, -2, 0, 1.5, 0.7], [0.1] * 7, t=0.2)

two_point("kinetic", "planar2r", K, [p6, p23], [1.5, 0.4])
two_point("arc_length", "planar2r", A, [p6, p23], [1.2, 1.0])
two_point("combined_3r", "planar3r", C, [0, 0.5, 0.5], [0.8, 0.2, -0.3])


def with_limits(m):
    m.limits.lower.extend([-0.5, -2.0])
    m.limits.upper.extend([1.6, 2.5])
    m.options.method = pb.SOLVER_METHOD_IPOPT


def with_via(m):
    v = m.vias.add()
    v.node = 8
    v.q.extend([1.0, 1.5])
    m.report_progress = True


def with_speed(m):
    m.time_scaling.metric_speed = 2.0
    m.sampling.step = 0.05
    m.options.try_wraparound = False
    m.options.polish = False


two_point("limits_ipopt", "planar2r", K, [p6, p23], [1.5, 0.4], edit=with_limits)
two_point("via_progress", "planar2r", K, [p6, p23], [1.5, 0.4], edit=with_via)
two_point("metric_speed_step", "planar2r", K, [p6, p23], [7.0, 0.4], edit=with_speed)

metric("planar2r", "planar2r", K, [p6, p23], True)
metric("planar3r_combined", "planar3r", C, [0, 0, 0])
metric("ur5e", "ur5e", A, [0, -1, 1, 0, 1, 0])

for name, data in seeds.items():
    with open(os.path.join(out, name), "wb") as f:
        f.write(data)
print("%d seeds in %s" % (len(seeds), out))
