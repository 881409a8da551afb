#!/usr/bin/env python3
"""The paper's case (a): shoot, then solve back between the same end points, and plot.

Shoots the planar 2R arm under the arc-length metric from q0 = (π/6, 2π/3), q̇0 = (1, 1) for
1 s (paper Fig. 2, 3a), solves the two-point geodesic between its end points (streaming the
solver's progress), and checks that the solve recovers the initial rates. With matplotlib
installed it writes OUT/case_a.png (joint angles against time, and the end-effector path, a
straight line); without it, OUT/case_a.csv.

    python3 plot_paper_case.py --server 127.0.0.1:50051 --out .
"""

import argparse
import math
import os
import sys

import numpy as np

from geodesic_client import GeodesicClient, GeodesicError

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    plt = None


def plot(shot, path, file_name):
    fig, (joints, task) = plt.subplots(1, 2, figsize=(10, 4))
    for j, name in enumerate(shot.chain.joint_names):
        joints.plot(shot.trajectory.t, shot.trajectory.q[:, j], label=name)
    joints.set_xlabel("t [s]")
    joints.set_ylabel("q [rad]")
    joints.legend()
    task.plot(shot.trajectory.ee[:, 0], shot.trajectory.ee[:, 1], label="geodesic")
    if path.baseline is not None:
        task.plot(path.baseline.ee_path[:, 0], path.baseline.ee_path[:, 1], "--",
                  label="joint interpolation")
    task.set_aspect("equal")
    task.set_xlabel("x [m]")
    task.set_ylabel("y [m]")
    task.legend()
    fig.savefig(file_name, dpi=100)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--server", default="127.0.0.1:50051")
    parser.add_argument("--out", default=".", help="output directory")
    args = parser.parse_args()
    q0, qd0 = [math.pi / 6, 2 * math.pi / 3], [1.0, 1.0]
    with GeodesicClient(args.server) as client:
        shot = client.shoot("planar2r", "arc-length", q0, qd0, t_final=1.0)
        print("shot: %s, end effector %s -> %s" % (shot.outcome, shot.trajectory.ee[0, :2],
                                                     shot.trajectory.ee[-1, :2]))
        path = client.solve("planar2r", "arc-length", q0, shot.trajectory.q[-1], duration=1.0,
                            progress=lambda p: print("  iteration %d: energy %.12g"
                                                     % (p.iteration, p.objective)))
        print("solve: %s, length %.12g (joint interpolation %.12g)"
              % (path.outcome, path.length, path.baseline.length))
        print("initial rates recovered: %s (shot %s), difference %.2e"
              % (path.trajectory.qd[0], qd0, np.abs(path.trajectory.qd[0] - qd0).max()))
    if plt is not None:
        file_name = os.path.join(args.out, "case_a.png")
        plot(shot, path, file_name)
    else:
        file_name = os.path.join(args.out, "case_a.csv")
        tr = shot.trajectory
        np.savetxt(file_name, np.column_stack([tr.t, tr.q, tr.qd, tr.ee[:, :2]]), delimiter=",",
                   header="t,q1,q2,qd1,qd2,x,y", comments="", fmt="%.17g")
        print("matplotlib is not installed: wrote the samples as CSV instead")
    print("wrote %s" % file_name)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except GeodesicError as e:
        print("error: %s" % e, file=sys.stderr)
        sys.exit(3)
