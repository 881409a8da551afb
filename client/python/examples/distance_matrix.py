#!/usr/bin/env python3
"""A planner loop: the geodesic distance matrix of a set of configurations, then a tour.

1. Draws --count random configurations of the robot (seeded) within --spread rad of zero.
2. Computes every pairwise geodesic length in one SolveTwoPointBatch call (solve_batch), solved
   in parallel on the server's idle slots, with a progress line as items complete.
3. Plans a tour visiting every configuration, nearest neighbour first under the metric, and
   solves each leg with solve() for its trajectory (time-scaled to --leg-seconds).
4. Prints the matrix, the tour and its length; --csv FILE writes the matrix.

    python3 distance_matrix.py --server 127.0.0.1:50051 --robot planar2r --metric kinetic
"""

import argparse
import sys

import numpy as np

from geodesic_client import GeodesicClient, GeodesicError, SolveOptions


def greedy_tour(distances: np.ndarray) -> list:
    """Visit order from configuration 0, always to the nearest unvisited one."""
    order, left = [0], set(range(1, len(distances)))
    while left:
        here = order[-1]
        nearest = min(left, key=lambda j: distances[here, j])
        order.append(nearest)
        left.remove(nearest)
    return order


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--server", default="127.0.0.1:50051",
                        help="host:port, a comma-separated list (round-robin), or dns:///...")
    parser.add_argument("--tls-ca", help="CA of the server certificate (TLS)")
    parser.add_argument("--token", help="bearer token (default: $GEODESIC_TOKEN)")
    parser.add_argument("--robot", default="planar2r")
    parser.add_argument("--metric", default="kinetic")
    parser.add_argument("--count", type=int, default=8, help="configurations")
    parser.add_argument("--spread", type=float, default=1.5, help="rad, half-width of the box")
    parser.add_argument("--nodes", type=int, default=32, help="N per two-point solve")
    parser.add_argument("--leg-seconds", type=float, default=1.0, help="duration of a leg, s")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--timeout", type=float, default=120.0, help="per call, s")
    parser.add_argument("--csv", help="write the distance matrix here")
    args = parser.parse_args()

    with GeodesicClient(args.server, tls_ca=args.tls_ca, token=args.token,
                        timeout=args.timeout) as client:
        dof = next(r.dof for r in client.robots() if r.name == args.robot)
        rng = np.random.default_rng(args.seed)
        configs = rng.uniform(-args.spread, args.spread, size=(args.count, dof))

        def report(items, done, total):
            print("\r%d/%d pairs solved" % (done, total), end="", file=sys.stderr, flush=True)

        batch = client.solve_batch(args.robot, args.metric, configs, nodes=args.nodes,
                                   options=SolveOptions(search="local"), on_items=report)
        print(file=sys.stderr)
        distances = batch.distance_matrix()
        np.set_printoptions(precision=4, suppress=True, linewidth=120)
        print("geodesic distance matrix (%s, %s metric, %d configurations):"
              % (args.robot, args.metric, args.count))
        print(distances)
        if args.csv:
            np.savetxt(args.csv, distances, delimiter=",", fmt="%.17g")
        if np.isnan(distances).any():
            print("some pairs did not converge: %d failed, %d not converged"
                  % (batch.items_failed, batch.items_not_converged), file=sys.stderr)
            return 1

        order = greedy_tour(distances)
        total = 0.0
        for a, b in zip(order, order[1:]):
            leg = client.solve(args.robot, args.metric, configs[a], configs[b], nodes=args.nodes,
                               options=SolveOptions(search="local"), duration=args.leg_seconds,
                               samples=21)
            total += leg.length
            print("leg %d -> %d: length %.6f, %s, %d samples, ends at %s"
                  % (a, b, leg.length, leg.outcome, len(leg.trajectory),
                     np.array2string(leg.trajectory.q[-1], precision=4)))
        print("tour %s: length %.12g" % (" ".join(map(str, order)), total))
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except GeodesicError as e:
        print("error: %s" % e, file=sys.stderr)
        sys.exit(3)
