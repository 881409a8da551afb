#!/usr/bin/python3
"""End-to-end tests of the `geodesic` CLI against real geodesic_server processes on loopback.

Usage: cli_e2e_test.py GEODESIC_CLI GEODESIC_SERVER [unittest args, e.g. Formats]
Each test class starts its own server(s) on a free port (--listen 127.0.0.1:0, port read from the
server's "listening" log line) and stops them with SIGTERM.
"""
import csv
import io
import json
import math
import os
import pty
import re
import signal
import subprocess
import sys
import tempfile
import time
import unittest
import xml.etree.ElementTree as ET

CLI = SERVER = None
HERE = os.path.dirname(os.path.abspath(__file__))
EXIT_USAGE, EXIT_SERVER, EXIT_UNREACHABLE, EXIT_NOT_CONVERGED = 2, 3, 4, 5


class Server:
    def __init__(self, *extra):
        # The log goes to a file, not a pipe: a pipe nobody drains would block a chatty server.
        self.log_file = tempfile.NamedTemporaryFile(prefix="geodesic_server_", suffix=".log")
        self.proc = subprocess.Popen([SERVER, "--listen", "127.0.0.1:0", "--log-level", "info",
                                      *extra],
                                     stdout=self.log_file, stderr=subprocess.STDOUT)
        deadline = time.time() + 30
        self.port = None
        while time.time() < deadline and self.proc.poll() is None:
            m = re.search(r"listening.*port=(\d+)", self.log())
            if m:
                self.port = int(m.group(1))
                break
            time.sleep(0.02)
        if self.port is None:
            self.stop()
            raise RuntimeError("server did not start: " + self.log())
        self.address = "127.0.0.1:%d" % self.port

    def log(self):
        with open(self.log_file.name) as f:
            return f.read()

    def stop(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self.log_file.close()


def run(*args, timeout=120):
    return subprocess.run([CLI] + list(args), capture_output=True, text=True, timeout=timeout)


class WithServer(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = Server()

    @classmethod
    def tearDownClass(cls):
        cls.server.stop()

    def cli(self, *args, expect=0):
        r = run(*(list(args) + ["--server", self.server.address]))
        self.assertEqual(r.returncode, expect, "args %s\nstdout:\n%s\nstderr:\n%s" %
                         (args, r.stdout[-3000:], r.stderr[-3000:]))
        return r


COMMANDS = {
    "shoot": ["shoot", "--example", "a"],
    "solve": ["solve", "--example", "a", "--nodes", "16"],
    "metric": ["metric", "--example", "c"],
    "robots": ["robots"],
    "health": ["health"],
}


class Formats(WithServer):
    def test_every_subcommand_in_every_format(self):
        for name, args in COMMANDS.items():
            for fmt in ("table", "csv", "json"):
                with self.subTest(command=name, format=fmt):
                    out = self.cli(*(args + ["--format", fmt])).stdout
                    self.assertTrue(out.strip())
                    if fmt == "csv":
                        rows = list(csv.reader(io.StringIO(out)))
                        self.assertGreaterEqual(len(rows), 2)
                        self.assertTrue(all(len(r) == len(rows[0]) for r in rows), name)
                    elif fmt == "json":
                        for line in out.splitlines():
                            self.assertIsInstance(json.loads(line), dict)
                    else:
                        self.assertNotIn("{", out.splitlines()[0])

    def test_table_summary_has_outcome_and_baseline_comparison(self):
        out = self.cli("solve", "--example", "a").stdout
        self.assertRegex(out, r"outcome:\s+CONVERGED")
        m = re.search(r"baseline length:\s+([0-9.]+) \(joint interpolation; geodesic saves "
                      r"([0-9.]+) %\)", out)
        self.assertIsNotNone(m, out)
        length = float(re.search(r"\nlength:\s+([0-9.]+)", out).group(1))
        # Case (a) is a straight end-effector segment from (0, 1) to (-1.5, 1 - √3/2): length √3.
        self.assertAlmostEqual(length, math.sqrt(3.0), places=9)
        self.assertGreater(float(m.group(1)), length)
        self.assertAlmostEqual(float(m.group(2)), 100 * (1 - length / float(m.group(1))), places=1)


def read_csv(text):
    rows = list(csv.reader(io.StringIO(text)))
    return rows[0], [[float(v) for v in r] for r in rows[1:]]


class CaseACsv(WithServer):
    def check_straight_constant_speed(self, header, rows):
        self.assertEqual(header, ["t", "q.joint1", "q.joint2", "qd.joint1", "qd.joint2",
                                  "qdd.joint1", "qdd.joint2", "x", "y", "z", "speed"])
        t0, x0, y0 = rows[0][0], rows[0][7], rows[0][8]
        t1, x1, y1 = rows[-1][0], rows[-1][7], rows[-1][8]
        for t, q0, q1, _, _, _, _, x, y, z, speed in rows:
            # Independent forward kinematics of the unit 2R arm.
            self.assertAlmostEqual(x, math.cos(q0) + math.cos(q0 + q1), delta=1e-12)
            self.assertAlmostEqual(y, math.sin(q0) + math.sin(q0 + q1), delta=1e-12)
            self.assertEqual(z, 0.0)
            # On the straight segment, at constant speed: p(t) = p0 + (t - t0)/(t1 - t0) (p1 - p0).
            s = (t - t0) / (t1 - t0)
            self.assertAlmostEqual(x, x0 + s * (x1 - x0), delta=1e-9)
            self.assertAlmostEqual(y, y0 + s * (y1 - y0), delta=1e-9)
            self.assertAlmostEqual(speed, math.sqrt(3.0), delta=1e-9)

    def test_shoot_case_a_end_effector_straight_to_1e9(self):
        header, rows = read_csv(self.cli("shoot", "--example", "a", "--samples", "201",
                                         "--format", "csv").stdout)
        self.assertEqual(len(rows), 201)
        self.assertEqual(rows[0][1:5], [math.pi / 6, 2 * math.pi / 3, 1.0, 1.0])
        # The paper's line: from (0, 1) with velocity J q̇0 = (-3/2, -√3/2).
        self.assertAlmostEqual(rows[-1][header.index("x")], -1.5, delta=1e-9)
        self.assertAlmostEqual(rows[-1][header.index("y")], 1 - math.sqrt(3) / 2, delta=1e-9)
        self.check_straight_constant_speed(header, rows)

    def test_solve_case_a_end_effector_straight_to_1e9(self):
        header, rows = read_csv(self.cli("solve", "--example", "a", "--format", "csv").stdout)
        self.check_straight_constant_speed(header, rows)


class Json(WithServer):
    def ndjson(self, *args):
        return [json.loads(l) for l in self.cli(*(list(args) + ["--format", "json"])).stdout.splitlines()]

    def test_shoot_stream_parses_back(self):
        msgs = self.ndjson("shoot", "--example", "b", "--samples", "300", "--batch-size", "64")
        self.assertIn("summary", msgs[-1])
        self.assertTrue(all("samples" in m for m in msgs[:-1]))
        summary = msgs[-1]["summary"]
        self.assertEqual(summary["outcome"], "SHOOT_OUTCOME_COMPLETED")
        samples = [s for m in msgs[:-1] for s in m["samples"]["samples"]]
        self.assertEqual(len(samples), 300)
        self.assertEqual(summary["sampleCount"], 300)
        self.assertEqual([m["samples"]["firstIndex"] for m in msgs[:-1]], [0, 64, 128, 192, 256])
        # Kinetic energy is conserved along the geodesic: q̇ᵀMq̇ = 4 at the paper's start.
        for s in samples:
            self.assertAlmostEqual(s["speedSq"], 4.0, delta=1e-8)

    def test_solve_recovers_paper_rates(self):
        msgs = self.ndjson("solve", "--example", "b")
        summary = msgs[-1]["summary"]
        self.assertEqual(summary["outcome"], "TWO_POINT_OUTCOME_CONVERGED")
        for v in summary["v0"]:
            self.assertAlmostEqual(v, 1.0, delta=1e-7)
        self.assertGreater(summary["baseline"]["length"], summary["length"])
        self.assertEqual(len(summary["baseline"]["eePath"]), len(summary["baseline"]["path"]))

    def test_metric_matches_paper_eq_11(self):
        (msg,) = self.ndjson("metric", "--example", "b")
        q1 = 2 * math.pi / 3
        c2 = math.cos(q1)
        expected = [3 + 2 * c2, 1 + c2, 1 + c2, 1]  # paper eq. 11 with unit lengths and masses
        self.assertEqual((msg["g"]["rows"], msg["g"]["cols"]), (2, 2))
        for a, b in zip(msg["g"]["data"], expected):
            self.assertAlmostEqual(a, b, delta=1e-12)
        self.assertTrue(msg["positiveDefinite"])

    def test_robots_and_health(self):
        (robots,) = self.ndjson("robots")
        names = {r["name"]: r["dof"] for r in robots["robots"]}
        self.assertEqual(names.get("planar2r"), 2)
        self.assertEqual(names.get("planar3r"), 3)
        (health,) = self.ndjson("health")
        self.assertEqual(health["status"], "SERVING")


def curves(path):
    root = ET.parse(path).getroot()  # raises on invalid XML
    ns = "{http://www.w3.org/2000/svg}"
    return root, [e for e in root.iter(ns + "polyline") if e.get("class") == "curve"]


class Svg(WithServer):
    def test_shoot_2r_figure(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "a.svg")
            self.cli("shoot", "--example", "a", "--plot", path)
            root, cs = curves(path)
            ids = [c.get("data-series") for c in cs]
            # 2 angles, 2 rates, end-effector path, baseline path (Fig. 3b), metric speed.
            self.assertEqual(ids, ["q0", "q1", "qd0", "qd1", "ee", "baseline-ee", "speed"])
            texts = [t.text for t in root.iter("{http://www.w3.org/2000/svg}text")]
            for label in ("t [s]", "x [m]", "y [m]", "joint angle q [rad]", "geodesic",
                          "joint interpolation (baseline)"):
                self.assertIn(label, texts)
            for c in cs:
                self.assertGreaterEqual(len(c.get("points").split()), 100)

    def test_solve_3r_figure(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "c.svg")
            out = self.cli("solve", "--example", "c", "--plot", path).stdout
            self.assertIn("(9 curves)", out)
            _, cs = curves(path)
            self.assertEqual(len(cs), 9)

    def test_unwritable_plot_path(self):
        r = self.cli("shoot", "--example", "a", "--plot", "/nonexistent-dir/x.svg", expect=6)
        self.assertIn("cannot write /nonexistent-dir/x.svg", r.stderr)


class PinvBaselines(WithServer):
    """--baseline joint|pinv|all: the Lagrange-multiplier (pseudo-inverse) baseline of Fig. 9b."""

    BENT_C = ["--example", "c", "--q0", "0,0.6,0.6"]  # case (c) without the outstretched start

    def number(self, label, out):
        m = re.search(r"\n%s:\s+([-0-9.e+]+)" % re.escape(label), out)
        self.assertIsNotNone(m, "%s missing in\n%s" % (label, out))
        return float(m.group(1))

    def test_case_c_prints_both_and_says_which_is_shorter(self):
        # Case (c) starts outstretched (q0 = 0): no finite joint rate moves the end effector
        # inwards along the line, so the pinv baseline reports the singularity instead of numbers.
        for cmd in (["solve", "--example", "c"], ["shoot", "--example", "c", "--t-final", "0.25"]):
            with self.subTest(command=cmd[0]):
                out = self.cli(*(cmd + ["--baseline", "all"])).stdout
                self.number("baseline length", out)
                self.assertRegex(out, r"pinv baseline:\s+not available: SINGULAR: J M.* singular")
                self.assertRegex(out, r"shortest under the metric:\s+geodesic \(geodesic "
                                      r"[0-9.]+ < joint interpolation [0-9.]+\)")
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "c.svg")
            self.cli("solve", "--example", "c", "--baseline", "all", "--plot", path)
            ids = [c.get("data-series") for c in curves(path)[1]]
            self.assertIn("baseline-ee", ids)
            self.assertNotIn("pinv-ee", ids)  # a single point at the singular start

    def test_bent_case_c_compares_three_lengths_and_draws_the_pinv_path(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "c.svg")
            out = self.cli("solve", *self.BENT_C, "--baseline", "all", "--plot", path).stdout
            lengths = {"geodesic": self.number("length", out),
                       "joint interpolation": self.number("baseline length", out),
                       "pinv": self.number("pinv baseline length", out)}
            self.assertGreater(self.number("pinv baseline energy", out), 0)
            self.assertGreater(self.number("pinv end from q1", out), 1e-3)  # redundant: elsewhere
            shortest = re.search(r"shortest under the metric:\s+([a-z ]+) \(", out).group(1)
            self.assertEqual(shortest, min(lengths, key=lengths.get))
            _, cs = curves(path)
            ids = [c.get("data-series") for c in cs]
            self.assertIn("baseline-ee", ids)
            self.assertIn("pinv-ee", ids)
            self.assertIn("(%d curves)" % len(cs), out)
            pinv = next(c for c in cs if c.get("data-series") == "pinv-ee")
            self.assertEqual(len(pinv.get("points").split()), 101)

    def test_pinv_path_is_on_the_line_between_the_geodesics_ends(self):
        out = self.cli("solve", *self.BENT_C, "--baseline", "pinv", "--format", "json").stdout
        messages = [json.loads(line) for line in out.splitlines()]
        samples = [s for m in messages if "samples" in m for s in m["samples"]["samples"]]
        summary = messages[-1]["summary"]
        pinv = summary["pinvBaseline"]
        self.assertEqual(pinv["outcome"], "PINV_BASELINE_OUTCOME_COMPLETED")
        p0 = [samples[0]["ee"].get(k, 0.0) for k in ("x", "y")]
        p1 = [samples[-1]["ee"].get(k, 0.0) for k in ("x", "y")]
        for i, e in enumerate(pinv["eePath"]):
            s = i / 100.0
            expected = [a + s * (b - a) for a, b in zip(p0, p1)]
            self.assertLess(math.dist([e.get("x", 0.0), e.get("y", 0.0)], expected), 1e-9)
        q_end = pinv["path"][-1]["q"]
        q1 = summary["q1Target"]
        self.assertAlmostEqual(math.dist(q_end, q1), pinv["endDistance"], places=12)

    def test_pinv_only_hides_the_joint_baseline(self):
        out = self.cli("solve", *self.BENT_C, "--baseline", "pinv").stdout
        self.assertNotIn("\nbaseline length:", out)
        self.assertRegex(out, r"shortest under the metric:\s+geodesic \(geodesic [0-9.]+ < "
                              r"pinv [0-9.]+\)")

    def test_bad_baseline_flag_and_too_few_joints(self):
        r = self.cli("solve", "--example", "c", "--baseline", "lagrange", expect=2)
        self.assertIn("--baseline", r.stderr)
        r = self.cli("solve", "--lengths", "1", "--masses", "1", "--metric", "kinetic", "--q0", "0",
                     "--q1", "1", "--baseline", "pinv", expect=3)
        self.assertIn("INVALID_ARGUMENT", r.stderr)
        self.assertIn("baseline_kind", r.stderr)
        self.assertIn("1 joints for 2 coordinates", r.stderr)


SVG_NS = "{http://www.w3.org/2000/svg}"


def svg_points(element):
    nums = [float(v) for v in element.get("points").replace(",", " ").split()]
    return list(zip(nums[0::2], nums[1::2]))


ARM2_URDF = """<?xml version="1.0"?>
<robot name="arm2">
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0 0 0.2"/><mass value="2"/>
    <inertia ixx="0.02" iyy="0.02" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l2"><inertial><origin xyz="0.4 0 0"/><mass value="1"/>
    <inertia ixx="0.005" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tool"/>
  <joint name="j1" type="continuous"><parent link="base"/><child link="l1"/>
    <axis xyz="0 0 1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.1 0 0.4"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2.5" effort="10" velocity="2"/></joint>
  <joint name="jt" type="fixed"><parent link="l2"/><child link="tool"/>
    <origin xyz="0.8 0 0"/></joint>
</robot>
"""


class Surface(WithServer):
    """The Riemannian surface (paper Fig. 5): metric --surface, shoot/solve --plot-surface."""

    def load(self, path):
        root = ET.parse(path).getroot()  # raises on invalid XML
        self.assertEqual(root.get("data-figure"), "surface")
        _, _, width, height = (float(v) for v in root.get("viewBox").split())
        # Nothing outside the canvas: every point, circle and text anchor.
        for e in root.iter():
            pts = svg_points(e) if e.get("points") is not None else []
            if e.tag == SVG_NS + "circle":
                r = float(e.get("r"))
                cx, cy = float(e.get("cx")), float(e.get("cy"))
                pts += [(cx - r, cy - r), (cx + r, cy + r)]
            if e.tag == SVG_NS + "text":
                pts.append((float(e.get("x")), float(e.get("y"))))
            for x, y in pts:
                self.assertTrue(0 <= x <= width and 0 <= y <= height, (e.tag, x, y))
        with open(path) as f:
            text = f.read()
        self.assertNotIn("nan", text.lower())
        self.assertNotIn("inf", text.lower().replace("font", ""))
        return root

    def count(self, root, attribute, value=None):
        return [e for e in root.iter() if e.get(attribute) is not None and
                (value is None or e.get(attribute) == value)]

    def lines(self, root, kind):
        return {e.get("data-line") for e in self.count(root, "data-grid", kind)}

    def notes(self, root):
        return {e.get("data-note"): e.text for e in root.iter(SVG_NS + "text")
                if e.get("data-note")}

    def test_metric_surface_kinetic_is_a_full_turn(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "surface.svg")
            out = self.cli("metric", "--robot", "planar2r", "--metric", "kinetic", "--q",
                           "0.5,1", "--surface", path).stdout
            m = re.search(r"surface written to .* \(k 1, full turn, 1 sheet\(s\), (\d+) facets, "
                          r"(\d+) θ1 lines, (\d+) θ2 lines\)", out)
            self.assertIsNotNone(m, out)
            # The first fundamental form against the server's g between the sampled θ2.
            err = float(re.search(r"isometry check: max \|I - g\|/\|g\| = (\S+) at 8 points",
                                  out).group(1))
            self.assertLess(err, 1e-9)
            root = self.load(path)
            self.assertEqual(root.get("data-full-turn"), "true")
            self.assertEqual(len(self.count(root, "data-facet")), int(m.group(1)))
            self.assertEqual(len(self.lines(root, "theta1")), int(m.group(2)))
            self.assertEqual(len(self.lines(root, "theta2")), int(m.group(3)))
            self.assertEqual(len(self.count(root, "data-marker", "q")), 1)
            self.assertEqual(self.count(root, "data-curve"), [])
            # Hidden parts of the grid are drawn dashed: the back of the barrel is there.
            self.assertTrue(self.count(root, "data-hidden", "1"))
            notes = self.notes(root)
            self.assertIn("full-turn", notes)
            # A partial angle needs |d√g11/dσ| > 1, which no metric the server offers reaches
            # (θ1 rotates the arm rigidly: √g11 is 1-Lipschitz); the gtest covers it with a
            # synthetic metric.
            self.assertNotIn("partial-angle", notes)
            self.assertNotIn("Partial angle", out)

    def test_shoot_arc_length_geodesic_is_straight_on_the_flat_disc(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "a.svg")
            out = self.cli("shoot", "--example", "a", "--plot-surface", path).stdout
            self.assertIn("2 sheet(s)", out)
            self.assertIn("geodesic 101 samples", out)
            self.assertRegex(out, r"g singular at θ2 = -3.14159 0 ")
            root = self.load(path)
            self.assertEqual(root.get("data-sheets"), "2")
            self.assertIn("clipped", self.notes(root))
            pts = []
            for e in self.count(root, "data-curve", "geodesic"):
                pts += svg_points(e)
            self.assertGreaterEqual(len(pts), 101)
            # Case (a) moves the tip on a straight line; the surface is the workspace disc, so
            # the drawn curve (an orthographic image of a plane) is straight too.
            (x0, y0), (x1, y1) = pts[0], pts[-1]
            length = math.hypot(x1 - x0, y1 - y0)
            self.assertGreater(length, 100)
            for x, y in pts:
                self.assertLess(abs((x - x0) * (y1 - y0) - (y - y0) * (x1 - x0)) / length, 0.05)
            self.assertEqual(len(self.count(root, "data-marker", "start")), 1)
            self.assertEqual(len(self.count(root, "data-marker", "end")), 1)

    def test_solve_kinetic_plot_surface(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "k.svg")
            out = self.cli("solve", "--robot", "planar2r", "--metric", "kinetic", "--q0",
                           "0.5,1", "--q1", "2.5,-2.8", "--nodes", "32", "--plot-surface",
                           path, "--format", "csv").stdout
            self.assertTrue(out.startswith("t,"))  # the summary stays out of the CSV
            root = self.load(path)
            self.assertTrue(self.count(root, "data-curve", "geodesic"))

    def test_two_joint_urdf_arm_with_a_bounded_elbow(self):
        # Joint 2 is bounded (Chebyshev in θ2) and perpendicular to joint 1; under the arc-length
        # metric g is singular where the tip passes joint 1's axis. (This case once made the
        # adaptive panels split without end.)
        with tempfile.TemporaryDirectory() as d:
            urdf = os.path.join(d, "arm2.urdf")
            with open(urdf, "w") as f:
                f.write(ARM2_URDF)
            for metric in ("kinetic", "arc-length"):
                with self.subTest(metric=metric):
                    path = os.path.join(d, metric + ".svg")
                    out = self.cli("metric", "--urdf", urdf, "--ee-link", "tool", "--metric",
                                   metric, "--q", "0.3,0.5", "--surface", path).stdout
                    err = float(re.search(r"isometry check: max \|I - g\|/\|g\| = (\S+)",
                                          out).group(1))
                    self.assertLess(err, 1e-9)
                    root = self.load(path)
                    self.assertEqual(len(self.count(root, "data-marker", "q")), 1)
            self.assertIn("g singular at θ2 = -1.69612 1.69612", out)

    def test_refusals(self):
        r = self.cli("shoot", "--example", "c", "--plot-surface", "/tmp/never-written.svg",
                     expect=EXIT_USAGE)
        self.assertIn("the surface needs a 2-joint arm; this one has 3 joints", r.stderr)
        self.assertFalse(os.path.exists("/tmp/never-written.svg"))
        r = self.cli("metric", "--example", "a", "--surface", "/nonexistent-dir/s.svg",
                     expect=6)
        self.assertIn("cannot write /nonexistent-dir/s.svg", r.stderr)


PANDA_URDF = os.path.join(HERE, "..", "..", "core", "robots", "panda.urdf")


class RealArms(WithServer):
    """The real arms: by name and from a URDF file, joints named after the model."""

    def test_solve_ur5e_by_name_names_its_joints(self):
        header, rows = read_csv(self.cli(
            "solve", "--robot", "ur5e", "--metric", "kinetic", "--q0", "0,-1.2,1.5,-1,1.2,0",
            "--q1", "0.5,-1,1.2,-0.8,1.4,0.3", "--nodes", "24", "--format", "csv").stdout)
        names = ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint",
                 "wrist_2_joint", "wrist_3_joint"]
        self.assertEqual(header, ["t"] + ["q." + n for n in names] + ["qd." + n for n in names] +
                         ["qdd." + n for n in names] + ["x", "y", "z", "speed"])
        self.assertAlmostEqual(rows[-1][1], 0.5, delta=1e-8)
        # A spatial arm: the end effector leaves the x-y plane.
        self.assertGreater(max(abs(r[header.index("z")]) for r in rows), 0.05)

    def test_urdf_file_gives_the_same_answer_as_the_builtin(self):
        common = ["--metric", "kinetic", "--q0", "0,0.2,0,-1.5,0,1.8,0.5", "--qd0",
                  "0.3,0,0.2,0,0.1,0,0.4", "--t-final", "0.5", "--format", "csv"]
        _, by_name = read_csv(self.cli("shoot", "--robot", "panda", *common).stdout)
        _, from_file = read_csv(self.cli("shoot", "--urdf", PANDA_URDF, "--ee-link",
                                         "panda_hand_tcp", *common).stdout)
        self.assertEqual(by_name, from_file)

    def test_metric_of_a_real_arm(self):
        out = self.cli("metric", "--robot", "iiwa14", "--q", "0,0.5,0,-1,0,1,0",
                       "--format", "json").stdout
        r = json.loads(out)
        self.assertEqual(r["g"]["rows"], 7)
        self.assertTrue(r["positiveDefinite"])
        self.assertEqual(len(r["chainPoints"]), 9)  # base, 7 joints, end effector
        self.assertEqual(r["chain"]["endEffectorLink"], "iiwa_link_ee")

    def test_pose_metric_plot_has_two_projections(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "ur5e.svg")
            self.cli("shoot", "--robot", "ur5e", "--metric", "pose", "--rho", "0.5",
                     "--q0", "0.3,-1.2,1.5,-1,1.2,0.4", "--qd0", "0.2,-0.1,0.15,0.1,-0.2,0.3",
                     "--plot", path)
            root, cs = curves(path)
            ids = [c.get("data-series") for c in cs]
            self.assertIn("ee", ids)
            self.assertIn("ee-side", ids)
            self.assertIn("baseline-ee-side", ids)
            texts = [t.text for t in root.iter("{http://www.w3.org/2000/svg}text")]
            self.assertIn("z [m]", texts)
            self.assertIn("q0 (shoulder_pan_joint)", texts)

    def test_bad_urdf_and_missing_file(self):
        r = self.cli("shoot", "--urdf", PANDA_URDF, "--ee-link", "no_link", "--q0",
                     "0,0,0,0,0,0,0", "--qd0", "0,0,0,0,0,0,0", expect=EXIT_SERVER)
        self.assertIn("robot.urdf.end_effector_link", r.stderr)
        r = self.cli("shoot", "--urdf", "/nonexistent.urdf", "--ee-link", "x", "--q0", "0",
                     "--qd0", "0", expect=EXIT_USAGE)
        self.assertIn("cannot read /nonexistent.urdf", r.stderr)
        r = self.cli("shoot", "--urdf", PANDA_URDF, "--q0", "0", "--qd0", "0", expect=EXIT_USAGE)
        self.assertIn("--ee-link", r.stderr)


class TimeOptimal(WithServer):
    """--time-optimal: the samples keep the limits, the ends are at rest, and the ROS-shaped
    joint-trajectory JSON carries exactly the CSV's samples."""

    V, A = [1.0, 1.5], [2.0, 3.0]
    # The limits hold on the s-grid and, between its points, to the tolerance the summary's peak
    # ratios report (timing/ in core; the core tests check a dense resampling).
    TOL = 1e-5

    def solve(self, fmt, *extra):
        return self.cli("solve", "--example", "a", "--time-optimal", "--max-velocity", "1,1.5",
                        "--max-acceleration", "2,3", "--samples", "401", "--format", fmt,
                        *extra).stdout

    def test_samples_keep_the_limits_and_one_binds(self):
        header, rows = read_csv(self.solve("csv"))
        qd = [header.index("qd.joint1"), header.index("qd.joint2")]
        qdd = [header.index("qdd.joint1"), header.index("qdd.joint2")]
        worst = 0.0
        for r in rows:
            for i in range(2):
                ratio = max(abs(r[qd[i]]) / self.V[i], abs(r[qdd[i]]) / self.A[i])
                self.assertLessEqual(ratio, 1 + self.TOL, r)
                worst = max(worst, ratio)
        self.assertGreater(worst, 0.999)  # time-optimal: some limit is reached
        for i in range(2):  # rest to rest
            self.assertEqual(rows[0][qd[i]], 0.0)
            self.assertAlmostEqual(rows[-1][qd[i]], 0.0, delta=1e-12)
        # The same path as the default time law: it ends at the example's q1.
        _, plain = read_csv(self.cli("solve", "--example", "a", "--format", "csv").stdout)
        for i in (1, 2):
            self.assertAlmostEqual(rows[-1][i], plain[-1][i], delta=1e-9)

    def test_plot_draws_the_limit_bands_and_the_phase_plane(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "t.svg")
            self.solve("table", "--plot", path)
            _, cs = curves(path)
            by_id = {c.get("data-series"): c for c in cs}
            for band in ("qd-ratiolimit-upper", "qd-ratiolimit-lower", "qdd-ratiolimit-upper",
                         "qdd-ratiolimit-lower"):
                self.assertIn(band, by_id)
            for i in range(2):
                self.assertIn(f"qd-ratio{i}", by_id)
                self.assertIn(f"qdd-ratio{i}", by_id)
            for curve in ("phase-profile", "phase-velocity-limit", "phase-controllable-limit"):
                self.assertIn(curve, by_id)
            # In pixels, y grows downwards: the profile lies on or under the controllable limit,
            # which lies on or under the velocity limit (same panel, same scale), and the ratio
            # curves stay within their bands. The limit curves are drawn through thinned grid
            # points, so the profile (sampled in time) may cross their chords by a pixel where it
            # touches them; core checks the exact inequalities on the grid.
            def points(series):
                return [tuple(map(float, p.split(","))) for p in by_id[series].get("points").split()]

            def top_at(series, x):  # the curve's pixel y at pixel x (linear between points)
                pts = points(series)[1:-1]  # not the end chords, under ṡ ~ √s and ~ √(1 - s)
                for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
                    if x0 <= x <= x1 and x1 > x0:
                        return y0 + (y1 - y0) * (x - x0) / (x1 - x0)
                return None

            for x, y in points("phase-profile")[1:-1]:
                limit = top_at("phase-controllable-limit", x)
                if limit is not None:
                    self.assertGreaterEqual(y, limit - 1.0)
            for x, y in points("phase-controllable-limit"):
                cap = top_at("phase-velocity-limit", x)
                if cap is not None:
                    self.assertGreaterEqual(y, cap - 1.0)
            upper = points("qd-ratiolimit-upper")[0][1]
            lower = points("qd-ratiolimit-lower")[0][1]
            for i in range(2):
                for _, y in points(f"qd-ratio{i}"):
                    self.assertTrue(upper - 1.0 <= y <= lower + 1.0)
        # Without a plot the answer carries no phase plane (TimeOptimal.include_phase_plane).
        request = json.loads(self.cli("solve", "--example", "a", "--time-optimal",
                                      "--max-velocity", "1,1.5", "--max-acceleration", "2,3",
                                      "--print-request").stdout)
        self.assertFalse(request["timeScaling"]["timeOptimal"].get("includePhasePlane", False))

    def test_joint_trajectory_json_round_trips_the_csv(self):
        header, rows = read_csv(self.solve("csv"))
        doc = json.loads(self.solve("joint-trajectory"))
        self.assertEqual(doc["joint_names"], ["joint1", "joint2"])
        self.assertEqual(len(doc["points"]), len(rows))
        for point, r in zip(doc["points"], rows):
            self.assertEqual(point["positions"], r[1:3])
            self.assertEqual(point["velocities"], r[3:5])
            self.assertEqual(point["accelerations"], r[5:7])
            stamp = point["time_from_start"]
            self.assertIsInstance(stamp["sec"], int)
            self.assertTrue(0 <= stamp["nanosec"] < 10**9)
            self.assertAlmostEqual(stamp["sec"] + stamp["nanosec"] * 1e-9, r[0], delta=1e-9)

    def test_table_shows_the_time_law_and_the_active_limits(self):
        out = self.solve("table")
        self.assertRegex(out, r"time law:\s+time_optimal, OK")
        self.assertRegex(out, r"peak \|qd\|/v:\s+[0-9.]+ \(joint[12]\)")
        self.assertIn("active limits", out)
        self.assertRegex(out, r"(velocity|acceleration) of joint[12]")

    def test_shoot_retimed_to_rest(self):
        header, rows = read_csv(self.cli("shoot", "--example", "a", "--time-optimal",
                                         "--max-velocity", "1,1.5", "--max-acceleration", "2,3",
                                         "--format", "csv").stdout)
        self.assertEqual(rows[0][header.index("qd.joint1")], 0.0)
        self.assertGreater(rows[-1][0], 1.0)  # slower than the geodesic's own unit time

    def test_bad_limits_and_flag_combinations(self):
        r = self.cli("solve", "--example", "a", "--max-jerk", "3", expect=EXIT_USAGE)
        self.assertIn("--max-jerk needs --time-optimal", r.stderr)
        self.cli("solve", "--example", "a", "--time-optimal", "--duration", "2",
                 expect=EXIT_USAGE)
        # planar2r has no velocity or acceleration limits: the request must give them.
        r = self.cli("solve", "--example", "a", "--time-optimal", expect=EXIT_SERVER)
        self.assertIn("time_scaling.max_velocity", r.stderr)
        v = ["--max-velocity", "1,1"]
        r = self.cli("solve", "--example", "a", "--time-optimal", *v, expect=EXIT_SERVER)
        self.assertIn("time_scaling.max_acceleration", r.stderr)
        r = self.cli("solve", "--example", "a", "--time-optimal", *v, "--max-acceleration", "2",
                     expect=EXIT_SERVER)
        self.assertIn("time_scaling.max_acceleration", r.stderr)
        r = self.cli("solve", "--example", "a", "--time-optimal", *v, "--max-acceleration",
                     "2,-1", expect=EXIT_SERVER)
        self.assertIn("time_scaling.max_acceleration[1]", r.stderr)


class ExitCodes(WithServer):
    def test_bad_flag_is_usage_error(self):
        r = self.cli("shoot", "--no-such-flag", expect=EXIT_USAGE)
        self.assertIn("--no-such-flag", r.stderr)
        r = self.cli("shoot", "--q0", "0.1,abc", "--qd0", "1,1", expect=EXIT_USAGE)
        self.assertIn("--q0: entry 1 ('abc') is not a finite number", r.stderr)
        self.cli("solve", "--format", "xml", expect=EXIT_USAGE)

    def test_server_validation_error_prints_code_and_field(self):
        r = self.cli("shoot", "--robot", "planar2r", "--metric", "kinetic", "--q0", "0,0,0",
                     "--qd0", "1,1", expect=EXIT_SERVER)
        self.assertIn("INVALID_ARGUMENT", r.stderr)
        self.assertRegex(r.stderr, r"field q0\S*: .*expected 2")
        r = self.cli("metric", "--robot", "planar3r", "--metric", "arc-length", "--q", "0,0,0",
                     "--format", "json", expect=0)  # evaluating a singular metric is not an error
        r = self.cli("shoot", "--robot", "planar3r", "--metric", "arc-length", "--q0", "0,0,0",
                     "--qd0", "1,1,1", expect=EXIT_SERVER)
        self.assertIn("FAILED_PRECONDITION", r.stderr)

    def test_unconverged_solve(self):
        r = self.cli("solve", "--example", "c", "--max-iterations", "1", "--no-polish",
                     expect=EXIT_NOT_CONVERGED)
        self.assertRegex(r.stdout, r"outcome:\s+ITERATION_LIMIT")

    def test_no_server_is_reported_within_the_deadline(self):
        with _free_port() as port:
            start = time.time()
            r = run("health", "--server", "127.0.0.1:%d" % port, "--deadline", "1.5")
            elapsed = time.time() - start
        self.assertEqual(r.returncode, EXIT_UNREACHABLE, r.stderr)
        self.assertIn("unreachable", r.stderr)
        self.assertLess(elapsed, 1.5 + 1.0)
        r = run("solve", "--example", "a", "--server", "127.0.0.1:%d" % port, "--deadline", "1")
        self.assertEqual(r.returncode, EXIT_UNREACHABLE, r.stderr)


class _free_port:
    """A loopback port that nothing listens on (bound, then released)."""
    def __enter__(self):
        import socket
        s = socket.socket()
        s.bind(("127.0.0.1", 0))
        self.port = s.getsockname()[1]
        s.close()
        return self.port

    def __exit__(self, *exc):
        return False


class PaperExamples(WithServer):
    def test_presets_match_independent_scipy_endpoints(self):
        sys.path.insert(0, HERE)
        import paper_ivp_endpoints
        for name, (T, q1) in paper_ivp_endpoints.endpoints().items():
            with self.subTest(example=name):
                req = json.loads(run("solve", "--example", name, "--print-request").stdout)
                self.assertEqual(req["timeScaling"]["duration"], T)
                for a, b in zip(req["q1"], q1):
                    self.assertAlmostEqual(a, b, delta=1e-12)
                # The server's own shooting lands on the same point.
                _, rows = read_csv(self.cli("shoot", "--example", name, "--t-final", repr(T),
                                            "--format", "csv").stdout)
                n = len(q1)
                for a, b in zip(rows[-1][1:1 + n], q1):
                    self.assertAlmostEqual(a, b, delta=1e-8)
                # And the two-point solve recovers the paper's initial rates: v0 = T q̇0.
                msgs = [json.loads(l) for l in self.cli("solve", "--example", name, "--format",
                                                        "json").stdout.splitlines()]
                summary = msgs[-1]["summary"]
                self.assertEqual(summary["outcome"], "TWO_POINT_OUTCOME_CONVERGED")
                for v in summary["v0"]:
                    self.assertAlmostEqual(v, T * 1.0, delta=1e-7)

    def test_degrees_equal_radians(self):
        a = json.loads(run("shoot", "--q0", "30,120", "--qd0", "57.29577951308232,57.29577951308232",
                           "--degrees", "--print-request").stdout)
        b = json.loads(run("shoot", "--q0", "pi/6,2pi/3", "--qd0", "1,1", "--print-request").stdout)
        for x, y in zip(a["q0"] + a["qd0"], b["q0"] + b["qd0"]):
            self.assertAlmostEqual(x, y, delta=1e-15)


class Progress(WithServer):
    def test_progress_line_only_on_a_terminal(self):
        args = [CLI, "solve", "--example", "c", "--server", self.server.address]
        r = subprocess.run(args, capture_output=True, text=True, timeout=120)
        self.assertEqual(r.returncode, 0)
        self.assertNotIn("solving: iteration", r.stderr)
        master, slave = pty.openpty()
        p = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=slave)
        os.close(slave)
        chunks = []
        while True:
            try:
                data = os.read(master, 4096)
            except OSError:
                break
            if not data:
                break
            chunks.append(data)
        p.wait(timeout=120)
        os.close(master)
        self.assertEqual(p.returncode, 0)
        self.assertIn(b"solving: iteration", b"".join(chunks))


class Batch(WithServer):
    CONFIGS = [(0.1, 0.2), (1.5, -2.0), (3.0, 2.5), (-2.9, 0.4)]

    def write(self, name, text):
        path = os.path.join(self.tmp.name, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)
        self.configs = self.write("q.csv", "q0,q1\n" + "".join(
            "%r,%r\n" % q for q in self.CONFIGS))

    def test_distance_matrix_equals_single_solves(self):
        out = self.cli("batch", "--robot", "planar2r", "--metric", "kinetic", "--configs",
                       self.configs, "--format", "csv").stdout
        rows = list(csv.DictReader(io.StringIO(out)))
        self.assertEqual(sorted(int(r["index"]) for r in rows), list(range(6)))
        for r in rows:
            i, j = int(r["i"]), int(r["j"])
            self.assertLess(i, j)
            self.assertEqual(r["outcome"], "CONVERGED")
            single = self.cli("solve", "--robot", "planar2r", "--metric", "kinetic", "--q0",
                              "%r,%r" % self.CONFIGS[i], "--q1", "%r,%r" % self.CONFIGS[j],
                              "--format", "json").stdout.splitlines()[-1]
            self.assertEqual(float(r["length"]), json.loads(single)["summary"]["length"])

    def test_bad_pair_fails_alone_naming_its_field(self):
        pairs = self.write("p.csv", "0,1\n2,9\n1,0\n")
        r = self.cli("batch", "--robot", "planar2r", "--metric", "kinetic", "--configs",
                     self.configs, "--pairs", pairs, "--format", "csv", expect=EXIT_NOT_CONVERGED)
        rows = {int(row["index"]): row for row in csv.DictReader(io.StringIO(r.stdout))}
        self.assertEqual(sorted(rows), [0, 1, 2])
        self.assertEqual(rows[1]["outcome"], "ERROR")
        self.assertEqual(rows[1]["error_code"], "INVALID_ARGUMENT")
        self.assertEqual(rows[1]["error_field"], "pairs[1].j")
        self.assertAlmostEqual(float(rows[0]["length"]), float(rows[2]["length"]), delta=1e-10)

    def test_knn_and_json(self):
        out = self.cli("batch", "--robot", "planar2r", "--metric", "kinetic", "--configs",
                       self.configs, "--knn", "2", "--search", "local", "--format",
                       "json").stdout
        messages = [json.loads(line) for line in out.splitlines()]
        self.assertIn("summary", messages[-1])
        items = [it for m in messages[:-1] for it in m["items"]["items"]]
        self.assertEqual(sorted(int(it["index"]) for it in items), list(range(8)))


class LoadBalancing(unittest.TestCase):
    def test_requests_spread_round_robin_over_a_list_of_servers(self):
        servers = [Server() for _ in range(3)]
        try:
            target = ",".join(s.address for s in servers)
            r = run("robots", "--server", target, "--repeat", "9")
            self.assertEqual(r.returncode, 0, r.stderr)
            # round_robin cycles over the connected servers; the first requests may go out before
            # every connection is up, so the split is 3/3/3 only once all are READY.
            counts = {s.address: len(re.findall(r"peer ipv4:%s exit 0" % re.escape(s.address),
                                                r.stdout)) for s in servers}
            self.assertEqual(sum(counts.values()), 9, r.stdout)
            self.assertTrue(all(c >= 2 for c in counts.values()), counts)
            self.assertIn("requests per server (3 servers)", r.stdout)
            # One server gone: the others take every request.
            servers[1].stop()
            r = run("metric", "--example", "a", "--server", target, "--repeat", "6")
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            self.assertRegex(r.stdout, r"requests per server \(2 servers\)")
            # A dns:/// target with one address works too.
            r = run("health", "--server", "dns:///%s" % servers[0].address)
            self.assertEqual(r.returncode, 0, r.stderr)
        finally:
            for s in servers:
                s.stop()

    def test_batch_chunks_spread_over_servers(self):
        servers = [Server() for _ in range(2)]
        try:
            with tempfile.TemporaryDirectory() as tmp:
                configs = os.path.join(tmp, "q.csv")
                with open(configs, "w") as f:
                    for k in range(12):
                        f.write("%r,%r\n" % (0.5 * k - 3.0, 2.9 - 0.45 * k))
                target = ",".join(s.address for s in servers)
                args = ["batch", "--server", target, "--robot", "planar2r", "--metric",
                        "kinetic", "--configs", configs, "--search", "local", "--chunks", "8"]
                r = run(*args, "--format", "csv")
                self.assertEqual(r.returncode, 0, r.stderr)
                rows = list(csv.DictReader(io.StringIO(r.stdout)))
                self.assertEqual(sorted(int(row["index"]) for row in rows), list(range(66)))
                r = run(*args)
                self.assertEqual(r.returncode, 0, r.stderr)
                line = [l for l in r.stdout.splitlines() if l.startswith("servers:")][0]
                for s in servers:
                    self.assertIn(s.address, line)
        finally:
            for s in servers:
                s.stop()

    def test_malformed_target_is_usage_error(self):
        r = run("health", "--server", "127.0.0.1:1,nonsense")
        self.assertEqual(r.returncode, EXIT_USAGE)
        self.assertIn("entry 1 ('nonsense') is not host:port", r.stderr)


def make_certs(directory):
    """A throwaway CA and a server certificate for 127.0.0.1/localhost, made with openssl."""
    key = ["-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes"]
    def ossl(*args):
        subprocess.run(["openssl", *args], cwd=directory, check=True, capture_output=True)
    ossl("req", "-x509", *key, "-keyout", "ca.key", "-out", "ca.crt", "-days", "2",
         "-subj", "/CN=cli-test-ca")
    ossl("req", *key, "-keyout", "server.key", "-out", "server.csr", "-subj", "/CN=localhost")
    with open(os.path.join(directory, "server.ext"), "w") as f:
        f.write("subjectAltName=IP:127.0.0.1,DNS:localhost\n")
    ossl("x509", "-req", "-in", "server.csr", "-CA", "ca.crt", "-CAkey", "ca.key",
         "-CAcreateserial", "-days", "2", "-out", "server.crt", "-extfile", "server.ext")


class TlsAndToken(unittest.TestCase):
    """The CLI against a TLS server that needs a bearer token."""

    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory(prefix="geodesic-cli-tls-")
        d = cls.dir.name
        make_certs(d)
        cls.token_file = os.path.join(d, "token")
        with open(cls.token_file, "w") as f:
            f.write("cli-token-42\n")
        cls.ca = os.path.join(d, "ca.crt")
        cls.server = Server("--tls-cert", os.path.join(d, "server.crt"),
                            "--tls-key", os.path.join(d, "server.key"),
                            "--auth-token-file", cls.token_file)

    @classmethod
    def tearDownClass(cls):
        cls.server.stop()
        cls.dir.cleanup()

    def run_cli(self, *args, token=None, deadline="10"):
        env = dict(os.environ)
        env.pop("GEODESIC_TOKEN", None)
        if token is not None:
            env["GEODESIC_TOKEN"] = token
        return subprocess.run([CLI, *args, "--server", self.server.address, "--deadline", deadline],
                              capture_output=True, text=True, timeout=60, env=env)

    def test_tls_with_token_from_the_environment(self):
        r = self.run_cli("shoot", "--example", "a", "--format", "csv", "--tls-ca", self.ca,
                         token="cli-token-42")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(len(r.stdout.strip().splitlines()), 102)

    def test_token_file(self):
        r = self.run_cli("solve", "--example", "a", "--nodes", "16", "--tls-ca", self.ca,
                         "--token-file", self.token_file)
        self.assertEqual(r.returncode, 0, r.stderr)

    def test_missing_or_wrong_token_is_unauthenticated(self):
        for token in (None, "wrong"):
            with self.subTest(token=token):
                r = self.run_cli("shoot", "--example", "a", "--tls-ca", self.ca, token=token)
                self.assertEqual(r.returncode, EXIT_SERVER, r.stderr)
                self.assertIn("UNAUTHENTICATED", r.stderr)

    def test_health_needs_no_token(self):
        r = self.run_cli("health", "--tls-ca", self.ca)
        self.assertEqual(r.returncode, 0, r.stderr)

    def test_plaintext_cli_is_refused(self):
        r = self.run_cli("health", token="cli-token-42", deadline="2")
        self.assertEqual(r.returncode, EXIT_UNREACHABLE, r.stderr)


if __name__ == "__main__":
    CLI, SERVER = sys.argv[1], sys.argv[2]
    unittest.main(argv=[sys.argv[0]] + sys.argv[3:], verbosity=2)
