#!/usr/bin/python3
"""Checks the CLI's JSON answers to the paper's case (a), planar 2R (unit links) under the
arc-length metric from q0 = (pi/6, 2pi/3), qd0 = (1, 1), against a closed form computed here
with no project code:

  the end effector of an arc-length geodesic moves on a straight line at constant speed, so
  p(t) = p(q0) + t J(q0) qd0, q(1) is the inverse kinematics of p(1) on q0's elbow branch, and
  the two-point geodesic from q0 to q(1) has length |J(q0) qd0| = sqrt(3).

usage: check_paper_2r.py SOLVE_JSON SHOOT_JSON   (one canonical-JSON stream message per line)
"""

import json
import math
import sys

Q0 = (math.pi / 6, 2 * math.pi / 3)
QD0 = (1.0, 1.0)
# Two-point geodesics are discretized (N nodes); with the default settings the CLI's answer
# agrees with the closed form far better than this, but the test must not depend on N.
SOLVE_TOL = 1e-4
SHOOT_TOL = 1e-7  # Dopri5 at the CLI's default tolerances over 1 s


def fk(q):
    a, b = q[0], q[0] + q[1]
    return (math.cos(a) + math.cos(b), math.sin(a) + math.sin(b))


def jac_times(q, qd):
    a, b = q[0], q[0] + q[1]
    return (-math.sin(a) * qd[0] - math.sin(b) * (qd[0] + qd[1]),
            math.cos(a) * qd[0] + math.cos(b) * (qd[0] + qd[1]))


def ik(p, elbow_sign):
    c2 = (p[0] ** 2 + p[1] ** 2 - 2.0) / 2.0
    q2 = elbow_sign * math.acos(max(-1.0, min(1.0, c2)))
    q1 = math.atan2(p[1], p[0]) - math.atan2(math.sin(q2), 1.0 + math.cos(q2))
    return (q1, q2)


def stream(path):
    samples, summary = [], None
    with open(path, encoding="utf-8") as f:
        for line in f:
            line = line.strip()
            if not line:
                continue
            msg = json.loads(line)
            if "samples" in msg:
                samples += msg["samples"].get("samples", [])
            if "summary" in msg:
                summary = msg["summary"]
    if summary is None:
        raise SystemExit(f"{path}: no summary message")
    if not samples:
        raise SystemExit(f"{path}: no samples")
    return samples, summary


failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def main():
    p0 = fk(Q0)
    v = jac_times(Q0, QD0)
    speed = math.hypot(*v)
    p1 = (p0[0] + v[0], p0[1] + v[1])
    q1 = ik(p1, 1.0 if Q0[1] > 0 else -1.0)
    print(f"closed form: p0 = {p0}, v = {v}, |v| = {speed!r}, q(1) = {q1}")

    def off_line(sample):
        ee = sample.get("ee", {})
        d = (ee.get("x", 0.0) - p0[0], ee.get("y", 0.0) - p0[1])
        return abs(d[0] * v[1] - d[1] * v[0]) / speed  # distance from the line p0 + s v

    # -- Initial-value shooting --------------------------------------------------------------
    samples, summary = stream(sys.argv[2])
    check(summary.get("outcome") == "SHOOT_OUTCOME_COMPLETED",
          f"shoot outcome {summary.get('outcome')}")
    last = samples[-1]
    check(abs(last.get("t", 0.0) - 1.0) < 1e-12, f"shoot ends at t = {last.get('t')}")
    err_q = max(abs(a - b) for a, b in zip(last["q"], q1))
    check(err_q < SHOOT_TOL, f"shoot q(1) vs closed form: {err_q:.2e}")
    err_line = max(off_line(s) for s in samples)
    check(err_line < SHOOT_TOL, f"shoot end effector off the straight line by {err_line:.2e}")
    err_speed = max(abs(math.sqrt(s["speedSq"]) - speed) for s in samples if "speedSq" in s)
    check(err_speed < SHOOT_TOL, f"shoot metric speed vs |v|: {err_speed:.2e}")

    # -- Two-point geodesic from q0 to q(1) ---------------------------------------------------
    samples, summary = stream(sys.argv[1])
    check(summary.get("outcome") == "TWO_POINT_OUTCOME_CONVERGED",
          f"solve outcome {summary.get('outcome')} ({summary.get('message', '')})")
    length = summary.get("length", float("nan"))
    check(abs(length - speed) < SOLVE_TOL * speed,
          f"solve length {length!r} vs sqrt(3) = {speed!r}: {abs(length - speed):.2e}")
    err_ends = max(max(abs(a - b) for a, b in zip(samples[0]["q"], Q0)),
                   max(abs(a - b) for a, b in zip(samples[-1]["q"], q1)))
    check(err_ends < SOLVE_TOL, f"solve endpoints vs q0 and closed-form q(1): {err_ends:.2e}")
    err_line = max(off_line(s) for s in samples)
    check(err_line < SOLVE_TOL, f"solve end effector off the straight line by {err_line:.2e}")
    v0 = summary.get("v0", [])
    err_v0 = max(abs(a - b) for a, b in zip(v0, QD0)) if v0 else float("inf")
    check(err_v0 < 10 * SOLVE_TOL, f"solve initial velocity v0 {v0} vs shooting's qd0: {err_v0:.2e}")

    if failures:
        raise SystemExit(f"{len(failures)} check(s) failed")


if __name__ == "__main__":
    main()
