#!/usr/bin/python3
"""Side-by-side: the two-point solver against scipy's solve_bvp on 2R kinetic-metric cases.

Each case is paper case (b)'s start q0 = (pi/6, 2pi/3) with a chosen v0, shot to s = 1 by scipy's
own DOP853 (rtol 1e-13), so the BVP's answer v0 is known independently of both solvers. scipy
solve_bvp runs at tol 1e-8 and 1e-10; ours runs polished to 1e-10 (N = 64) through
`bench_two_point --compare`. Both are timed in process CPU time (less distorted than wall time on
a shared machine) as the median of repeated solves in one run; the ratio uses the scipy run at
tol 1e-8, which is less accurate than ours (so the ratio favours scipy).

Usage: /usr/bin/python3 tests/compare_scipy.py [path/to/bench_two_point]
"""

import json
import math
import statistics
import subprocess
import sys
import time

import numpy as np
from scipy.integrate import solve_bvp, solve_ivp

Q0 = np.array([math.pi / 6, 2 * math.pi / 3])
V0S = [np.array([1.0, 1.0]), np.array([0.7, -0.4]), np.array([-1.5, 0.3])]
REPS = 20


def metric(q2):
    """Kinetic metric of the paper's 2R arm (unit lengths, unit tip masses) and dM/dq2."""
    c, s = np.cos(q2), np.sin(q2)
    m = np.array([[3 + 2 * c, 1 + c], [1 + c, np.ones_like(c)]])
    dm = np.array([[-2 * s, -s], [-s, np.zeros_like(s)]])
    return m, dm


def rhs(_, y):
    """y = (q1, q2, v1, v2), vectorized over columns: geodesic acceleration
    M a = -(dM/dq2 v2) v + 1/2 [0, v^T dM/dq2 v]."""
    q2, v = y[1], y[2:4]
    m, dm = metric(q2)
    dmv = np.einsum("ijk,jk->ik", dm, v)  # (dM/dq2) v
    r = -dmv * v[1]
    r[1] += 0.5 * np.einsum("ik,ik->k", v, dmv)
    det = m[0, 0] * m[1, 1] - m[0, 1] * m[1, 0]
    a0 = (m[1, 1] * r[0] - m[0, 1] * r[1]) / det
    a1 = (-m[1, 0] * r[0] + m[0, 0] * r[1]) / det
    return np.vstack([v[0], v[1], a0, a1])


def shoot(v0):
    sol = solve_ivp(lambda t, y: rhs(t, y[:, None])[:, 0], (0, 1), np.concatenate([Q0, v0]),
                    method="DOP853", rtol=1e-13, atol=1e-14)
    return sol.y[0:2, -1]


def scipy_solve(q1, tol):
    def bc(ya, yb):
        return np.concatenate([ya[0:2] - Q0, yb[0:2] - q1])

    x = np.linspace(0, 1, 11)
    y = np.zeros((4, x.size))
    y[0:2] = Q0[:, None] + np.outer(q1 - Q0, x)
    y[2:4] = (q1 - Q0)[:, None]
    times = []
    for _ in range(REPS):
        t0 = time.process_time()
        sol = solve_bvp(rhs, bc, x, y, tol=tol, max_nodes=100000)
        times.append(time.process_time() - t0)
    return statistics.median(times), sol.y[2:4, 0], sol.status


def ours(binary, q1):
    out = subprocess.run([binary, "--compare", repr(Q0[0]), repr(Q0[1]), repr(q1[0]),
                          repr(q1[1]), str(REPS * 5)], capture_output=True, text=True,
                         check=True).stdout
    return json.loads(out)


def main():
    binary = sys.argv[1] if len(sys.argv) > 1 else "build/tests/bench/bench_two_point"
    print("CPU milliseconds per solve (median); err = max |v0 - v0_true|")
    print(f"{'v0':>14} | {'ours ms':>8} {'ours err':>9} | {'scipy 1e-8 ms':>13} {'err':>9} |"
          f" {'scipy 1e-10 ms':>14} {'err':>9} | {'ratio':>6}")
    ratios = []
    for v0 in V0S:
        q1 = shoot(v0)
        mine = ours(binary, q1)
        mine_err = float(np.max(np.abs(np.array(mine["v0"]) - v0)))
        t8, v8, s8 = scipy_solve(q1, 1e-8)
        t10, v10, s10 = scipy_solve(q1, 1e-10)
        e8 = float(np.max(np.abs(v8 - v0)))
        e10 = float(np.max(np.abs(v10 - v0)))
        ratio = t8 / mine["seconds"]
        ratios.append(ratio)
        print(f"{str(v0):>14} | {1e3 * mine['seconds']:8.3f} {mine_err:9.1e} |"
              f" {1e3 * t8:13.3f} {e8:9.1e} | {1e3 * t10:14.3f} {e10:9.1e} | {ratio:6.1f}"
              + ("" if s8 == 0 and s10 == 0 else f"  (scipy status {s8}/{s10})"))
    print(f"speed-up over scipy solve_bvp (tol 1e-8): {min(ratios):.1f}x to {max(ratios):.1f}x "
          f"(geometric mean {math.exp(statistics.mean(map(math.log, ratios))):.1f}x)")


if __name__ == "__main__":
    main()
