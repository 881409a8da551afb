#!/usr/bin/python3
"""End points q(T) of the paper's three initial-value geodesics, computed independently of the
project's C++ code: own planar-arm metric (arc-length G = J_eeᵀJ_ee, kinetic M = Σ m_i J_iᵀJ_i),
complex-step derivatives of g, geodesic equation g q̈ = -(Σ_j ∂_j g q̇_j) q̇ + ½ [q̇ᵀ ∂_m g q̇]_m,
SciPy DOP853 at rtol 1e-13.

These are the goals of `geodesic solve --example a|b|c` (client/paper_examples.cc). T is 1 s for
(a) and (b); for (c) it is 0.25 s because the paper's 3R geodesic stops being the shortest path
between its end points before t = 0.5 s (the two-point solver finds shorter paths for T = 0.5 and
T = 1), and the example is meant to recover the paper's initial rates.

Usage: paper_ivp_endpoints.py            prints one line per example: id,T,q1...
"""
import numpy as np
from scipy.integrate import solve_ivp

EXAMPLES = [  # id, metric, q0, qd0, T
    ("a", "arc", [np.pi / 6, 2 * np.pi / 3], [1.0, 1.0], 1.0),
    ("b", "kin", [np.pi / 6, 2 * np.pi / 3], [1.0, 1.0], 1.0),
    ("c", "comb", [0.0, 0.0, 0.0], [1.0, 1.0, 1.0], 0.25),
]


def tip_jacobian(q, i):
    """Translational Jacobian of the tip of link i (unit link lengths, relative angles)."""
    phi = np.cumsum(q)
    J = np.zeros((2, len(q)), dtype=q.dtype)
    for j in range(i + 1):
        for k in range(j, i + 1):
            J[0, j] += -np.sin(phi[k])
            J[1, j] += np.cos(phi[k])
    return J


def metric(q, kind):
    n = len(q)
    G = tip_jacobian(q, n - 1).T @ tip_jacobian(q, n - 1)
    M = sum(tip_jacobian(q, i).T @ tip_jacobian(q, i) for i in range(n))  # unit tip masses
    return {"arc": G, "kin": M, "comb": G + M}[kind]


def metric_derivatives(q, kind):
    h = 1e-30  # complex step: exact to rounding
    n = len(q)
    return [np.imag(metric(q.astype(complex) + 1j * h * np.eye(n)[k], kind)) / h for k in range(n)]


def rhs(_t, y, kind):
    n = len(y) // 2
    q, v = y[:n], y[n:]
    dg = metric_derivatives(q, kind)
    b = -sum(dg[j] * v[j] for j in range(n)) @ v + 0.5 * np.array([v @ dg[m] @ v for m in range(n)])
    return np.concatenate([v, np.linalg.solve(metric(q, kind), b)])


def endpoints():
    out = {}
    for name, kind, q0, qd0, T in EXAMPLES:
        sol = solve_ivp(rhs, (0.0, T), np.array(q0 + qd0), args=(kind,), method="DOP853",
                        rtol=1e-13, atol=1e-14)
        assert sol.status == 0, sol.message
        out[name] = (T, sol.y[: len(q0), -1])
    return out


if __name__ == "__main__":
    for name, (T, q1) in endpoints().items():
        print(",".join([name, repr(T)] + ["%.17g" % v for v in q1]))
