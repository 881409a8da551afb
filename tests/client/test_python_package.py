#!/usr/bin/python3
"""The Python client package (client/python) installed into a fresh virtual environment and run
against real geodesic_server processes.

Usage: test_python_package.py GEODESIC_CLI GEODESIC_SERVER [unittest args]

The driver creates `python3 -m venv --system-site-packages` in a temporary directory (Debian's
grpcio, protobuf and numpy come from the system), pip-installs a copy of client/python into it
offline (--no-index --no-build-isolation: the declared dependencies must be met by Debian's
packages), and re-runs this file with the venv's interpreter, which checks that geodesic_client
is imported from the venv and not from the source tree. Then:
  - the paper's three shooting cases and two two-point solves match the CLI's CSV
    (17 significant digits) to 1e-12;
  - errors arrive as GeodesicError subclasses carrying the field violations;
  - deadlines, cancellation (an event, a raising progress callback), progress callbacks;
  - EvaluateMetric against the 2R arm's closed-form inertia matrix and finite differences;
  - round-robin over two servers, TLS with a bearer token;
  - the examples run (small sizes).
"""

import csv
import io
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.normpath(os.path.join(HERE, "..", "..", "client", "python"))
CLI = SERVER = None
ENV_FLAG = "GEODESIC_PYTHON_PACKAGE_VENV"

# The paper's cases as the brief states them (client/paper_examples.cc names them a, b, c).
PAPER = {
    "a": ("planar2r", "arc-length", [math.pi / 6, 2 * math.pi / 3], [1.0, 1.0], 1.0),
    "b": ("planar2r", "kinetic", [math.pi / 6, 2 * math.pi / 3], [1.0, 1.0], 1.0),
    "c": ("planar3r", "combined", [0.0, 0.0, 0.0], [1.0, 1.0, 1.0], 1.0),
}
TOLERANCE = 1e-12


def install_and_rerun(argv):
    """Driver: venv + offline pip install of a copy of the package, then this file inside it."""
    with tempfile.TemporaryDirectory(prefix="geodesic-pyclient-") as tmp:
        venv = os.path.join(tmp, "venv")
        subprocess.run(["/usr/bin/python3", "-m", "venv", "--system-site-packages", venv],
                       check=True)
        # A copy: pip builds in the source tree, and parallel runs must not share build/.
        source = shutil.copytree(SOURCE, os.path.join(tmp, "src"),
                                 ignore=shutil.ignore_patterns("build", "*.egg-info",
                                                               "__pycache__"))
        python = os.path.join(venv, "bin", "python")
        subprocess.run([python, "-m", "pip", "install", "--quiet", "--no-index",
                        "--no-build-isolation", "--disable-pip-version-check", source],
                       check=True, cwd=tmp)
        env = dict(os.environ, **{ENV_FLAG: venv})
        for name in ("GEODESIC_TOKEN", "GEODESIC_TOKEN_FILE", "GEODESIC_TLS_CA",
                     "GEODESIC_TLS_CLIENT_CERT", "GEODESIC_TLS_CLIENT_KEY", "PYTHONPATH"):
            env.pop(name, None)
        # -P would keep the script's directory off sys.path (3.11); cwd is the temp dir either way.
        return subprocess.run([python, os.path.abspath(__file__)] + argv, env=env,
                              cwd=tmp).returncode


def cli(*args, timeout=120):
    r = subprocess.run([CLI, *args], capture_output=True, text=True, timeout=timeout)
    if r.returncode != 0:
        raise AssertionError("geodesic %s: exit %d\n%s" % (" ".join(args), r.returncode, r.stderr))
    return r.stdout


def cli_csv(*args):
    rows = list(csv.reader(io.StringIO(cli(*args, "--format", "csv"))))
    return rows[0], [[float(x) for x in row] for row in rows[1:]]


def requests_logged(server):
    """(rpc, code) of every request line of a server's text log."""
    return re.findall(r" request rpc=(\w+)\b.*? code=(\w+)", server.log())


class WithServer(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = e2e.Server()
        cls.client = gc.GeodesicClient(cls.server.address, timeout=60)

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        cls.server.stop()

    def assertMatchesCsv(self, header, rows, trajectory, dof):
        """The package's trajectory equals the CLI's CSV (t, q, qd, qdd, x, y, z, speed)."""
        self.assertEqual(len(header), 1 + 3 * dof + 4)
        self.assertEqual(len(rows), len(trajectory))
        tr = trajectory
        ours = np.column_stack([tr.t, tr.q, tr.qd, tr.qdd, tr.ee, tr.speed])
        theirs = np.array(rows)
        scale = np.maximum(1.0, np.abs(theirs))
        worst = np.max(np.abs(ours - theirs) / scale)
        self.assertLessEqual(worst, TOLERANCE, "worst relative difference %.3g" % worst)
        return worst


class Installed(unittest.TestCase):
    def test_imported_from_the_venv_with_its_own_stubs(self):
        venv = os.path.realpath(os.environ[ENV_FLAG])
        for module in (gc, gc.proto, gc.errors.error_details_pb2):
            self.assertTrue(os.path.realpath(module.__file__).startswith(venv), module.__file__)
        # The stubs live inside the package: no top-level geodesic or google.rpc module.
        import importlib.util
        self.assertIsNone(importlib.util.find_spec("geodesic"))
        import grpc
        self.assertTrue(hasattr(grpc, "insecure_channel"), "grpc is grpcio, not shadowed")


class Targets(unittest.TestCase):
    """Server strings become gRPC targets as the CLI's ResolveTarget makes them."""

    def test_resolve_target(self):
        resolve = gc.channel.resolve_target
        self.assertEqual(resolve("localhost:5"), "localhost:5")
        self.assertEqual(resolve("127.0.0.1:5,localhost:6"), "ipv4:127.0.0.1:5,127.0.0.1:6")
        self.assertEqual(resolve("[::1]:5,[::1]:6"), "ipv6:[::1]:5,[::1]:6")
        self.assertEqual(resolve("dns:///geodesic:50051"), "dns:///geodesic:50051")
        for bad, entry in (("a:1,b", "entry 1 ('b')"), ("a:0", "entry 0"), ("", "empty")):
            with self.subTest(bad=bad):
                with self.assertRaises(ValueError) as caught:
                    resolve(bad)
                self.assertIn(entry, str(caught.exception))


class PaperCases(WithServer):
    def test_shoot_matches_the_cli(self):
        for case, (robot, metric, q0, qd0, t_final) in PAPER.items():
            with self.subTest(case=case):
                # The CLI's --example uses the same inputs (its request, printed as JSON).
                request = json.loads(cli("shoot", "--example", case, "--print-request"))
                self.assertEqual(request["robot"]["builtinName"], robot)
                self.assertEqual(request["metric"]["kind"],
                                 "METRIC_KIND_" + metric.upper().replace("-", "_"))
                self.assertEqual(request["q0"], q0)
                self.assertEqual(request["qd0"], qd0)
                self.assertEqual(request["tFinal"], t_final)
                header, rows = cli_csv("shoot", "--example", case, "--server",
                                       self.server.address)
                shot = self.client.shoot(robot, metric, q0, qd0, t_final=t_final)
                self.assertTrue(shot.completed, shot.message)
                self.assertEqual(shot.trajectory.q.shape, (101, len(q0)))
                self.assertEqual(header[1], "q." + shot.chain.joint_names[0])
                worst = self.assertMatchesCsv(header, rows, shot.trajectory, len(q0))
                print("  case %s shoot: max relative difference to the CLI %.3g" % (case, worst))

    def test_solve_matches_the_cli(self):
        for case in ("a", "c"):
            with self.subTest(case=case):
                request = json.loads(cli("solve", "--example", case, "--print-request"))
                robot, metric, q0, qd0, _ = PAPER[case]
                header, rows = cli_csv("solve", "--example", case, "--server",
                                       self.server.address)
                seen = []
                path = self.client.solve(robot, metric, q0, request["q1"],
                                         duration=request["timeScaling"]["duration"],
                                         progress=seen.append)
                self.assertTrue(path.converged, path.message)
                self.assertEqual(len(seen), len(path.progress))
                self.assertGreaterEqual(len(seen), 1)
                worst = self.assertMatchesCsv(header, rows, path.trajectory, len(q0))
                print("  case %s solve: max relative difference to the CLI %.3g" % (case, worst))
                # The solve recovers the paper's initial rates (q1 is where they lead).
                np.testing.assert_allclose(path.trajectory.qd[0], qd0, atol=1e-8)
                self.assertLess(path.length, path.baseline.length)

    def test_batch_distance_matrix_equals_single_solves(self):
        configs = [[0.0, 0.0], [0.5, 1.0], [1.0, -0.5]]
        batch = self.client.solve_batch("planar2r", "kinetic", configs, nodes=32)
        d = batch.distance_matrix()
        self.assertEqual(batch.items_converged, 3)
        np.testing.assert_array_equal(d, d.T)
        for i, j in ((0, 1), (0, 2), (1, 2)):
            single = self.client.solve("planar2r", "kinetic", configs[i], configs[j], nodes=32)
            self.assertAlmostEqual(d[i, j], single.length, delta=1e-9)


class View(WithServer):
    """result.view() writes the CLI's --view page: the same template, three.js and viewer
    (byte for byte outside the page's JSON), and the same data to the last bit."""

    DATA = re.compile(r'(<script type="application/json" id="geodesic-view-data">)(.*?)'
                      r'(</script>)', re.S)

    def assertSamePage(self, cli_page, py_page):
        with open(cli_page, encoding="utf-8") as f:
            a = f.read()
        with open(py_page, encoding="utf-8") as f:
            b = f.read()
        self.assertEqual(self.DATA.sub(r"\1\3", a), self.DATA.sub(r"\1\3", b))
        worst = self.compare(json.loads(self.DATA.search(a).group(2)),
                             json.loads(self.DATA.search(b).group(2)), "data")
        self.assertEqual(worst, 0.0)  # the same answer (the server is deterministic), same digits
        return worst

    def compare(self, a, b, where):
        """The worst relative difference of two JSON values that must agree in all else."""
        if isinstance(a, (int, float)) and not isinstance(a, bool):
            self.assertIsInstance(b, (int, float), where)
            return abs(a - b) / max(1.0, abs(a))
        self.assertEqual(type(a), type(b), where)
        if isinstance(a, dict):
            self.assertEqual(list(a), list(b), where)
            return max([self.compare(a[k], b[k], where + "." + k) for k in a] or [0.0])
        if isinstance(a, list):
            self.assertEqual(len(a), len(b), where)
            return max([self.compare(x, y, "%s[%d]" % (where, i))
                        for i, (x, y) in enumerate(zip(a, b))] or [0.0])
        self.assertEqual(a, b, where)
        return 0.0

    def test_shoot_view_is_the_clis_page(self):
        robot, metric, q0, qd0, t_final = PAPER["a"]
        with tempfile.TemporaryDirectory() as d:
            cli_page, py_page = os.path.join(d, "cli.html"), os.path.join(d, "py.html")
            cli("shoot", "--example", "a", "--view", cli_page, "--server", self.server.address)
            shot = self.client.shoot(robot, metric, q0, qd0, t_final=t_final,
                                     include_baseline=True, chain_points=True)
            self.assertEqual(shot.trajectory.chain.shape, (101, 3, 3))
            self.assertEqual(shot.view(py_page), py_page)
            worst = self.assertSamePage(cli_page, py_page)
            print("  shoot view: max relative difference to the CLI's page %.3g" % worst)

    def test_solve_view_is_the_clis_page(self):
        request = json.loads(cli("solve", "--example", "c", "--print-request"))
        robot, _, q0, _, _ = PAPER["c"]
        m = request["metric"]
        with tempfile.TemporaryDirectory() as d:
            cli_page, py_page = os.path.join(d, "cli.html"), os.path.join(d, "py.html")
            cli("solve", "--example", "c", "--view", cli_page, "--server", self.server.address)
            path = self.client.solve(robot, gc.Metric("combined", c=m["c"], d=m["d"]), q0,
                                     request["q1"], duration=request["timeScaling"]["duration"],
                                     chain_points=True)
            path.view(py_page)
            worst = self.assertSamePage(cli_page, py_page)
            print("  solve view: max relative difference to the CLI's page %.3g" % worst)

    def test_view_needs_chain_points(self):
        robot, metric, q0, qd0, t_final = PAPER["b"]
        shot = self.client.shoot(robot, metric, q0, qd0, samples=5)
        self.assertIsNone(shot.trajectory.chain)
        with self.assertRaisesRegex(ValueError, "chain_points=True"):
            shot.view(os.path.join(tempfile.gettempdir(), "never-written.html"))


class Errors(WithServer):
    def assertField(self, error_type, field, call):
        with self.assertRaises(error_type) as caught:
            call()
        self.assertIn(field, caught.exception.fields, str(caught.exception))
        self.assertIsInstance(caught.exception, gc.GeodesicError)
        return caught.exception

    def test_fields_named(self):
        c = self.client
        e = self.assertField(gc.InvalidArgumentError, "q0",
                             lambda: c.shoot("planar2r", "kinetic", [0, 0, 0], [1, 1]))
        self.assertEqual(e.code.name, "INVALID_ARGUMENT")
        self.assertIsInstance(e, gc.InvalidRequestError)
        e = self.assertField(gc.InvalidArgumentError, "q0[1]",
                             lambda: c.shoot("planar2r", "kinetic", [0, math.nan], [1, 1]))
        self.assertEqual(e.field_violations[0].description, "is NaN")
        self.assertField(gc.InvalidArgumentError, "robot.builtin_name",
                         lambda: c.metric("no-such-arm", "kinetic", [0, 0]))
        self.assertField(gc.InvalidArgumentError, "nodes",
                         lambda: c.solve("planar2r", "kinetic", [0, 0], [1, 1], nodes=1))
        self.assertField(gc.OutOfRangeError, "q1[0]",
                         lambda: c.solve("planar2r", "kinetic", [0, 0], [1, 1],
                                         lower=[-1, -1], upper=[0.5, 2]))
        self.assertField(gc.FailedPreconditionError, "q0",
                         lambda: c.shoot("planar3r", "arc-length", [0, 0, 0], [1, 1, 1]))

    def test_batch_item_error_does_not_fail_the_batch(self):
        batch = self.client.solve_batch("planar2r", "kinetic", [[0, 0], [0.5, math.nan], [1, 1]],
                                        pairs=[(0, 1), (0, 2)], nodes=16)
        self.assertEqual(batch.items[0].error.code, "INVALID_ARGUMENT")
        self.assertEqual(batch.items[0].error.field, "configurations[1].q[1]")
        self.assertTrue(batch.items[1].converged)

    def test_client_side_argument_errors(self):
        with self.assertRaises(ValueError):
            self.client.shoot("planar2r", "no-such-metric", [0, 0], [1, 1])
        with self.assertRaises(ValueError):
            self.client.solve("planar2r", "kinetic", [0, 0], [1, 1], lower=[0, 0])
        with self.assertRaises(ValueError):
            gc.GeodesicClient("127.0.0.1:1,nohost")

    def test_unreachable_server(self):
        with gc.GeodesicClient("127.0.0.1:1") as dead:
            with self.assertRaises(gc.UnavailableError):
                dead.wait_ready(timeout=0.3)
            with self.assertRaises(gc.TransientError):
                dead.robots(timeout=5)


def slow_solve(client, **kwargs):
    """A solve that takes a second or more here (Panda, exhaustive search, N = 400)."""
    return client.solve("panda", "kinetic", [0, -0.5, 0, -2, 0, 1.5, 0.8],
                        [1, 0, 0.5, -1.5, 0, 2, 0], nodes=400,
                        options=gc.SolveOptions(search="exhaustive"), **kwargs)


class DeadlinesAndCancellation(WithServer):

    def code_of_next_request(self, call):
        """Runs call(), then returns the code the server logged for that request."""
        before = len(requests_logged(self.server))
        call()
        deadline = time.time() + 30
        while time.time() < deadline:  # the server logs a request when its handler ends
            logged = requests_logged(self.server)
            if len(logged) > before:
                self.assertEqual(len(logged), before + 1)
                return logged[-1][1]
            time.sleep(0.05)
        return None

    def test_deadline(self):
        def call():
            start = time.monotonic()
            with self.assertRaises(gc.DeadlineExceededError):
                slow_solve(self.client, timeout=0.2)
            self.assertLess(time.monotonic() - start, 2.0)

        self.assertEqual(self.code_of_next_request(call), "DEADLINE_EXCEEDED")

    def test_cancel_event_from_another_thread(self):
        def call():
            event = threading.Event()
            threading.Timer(0.2, event.set).start()
            start = time.monotonic()
            with self.assertRaises(gc.CancelledError):
                slow_solve(self.client, cancel=event)
            self.assertLess(time.monotonic() - start, 2.0)

        self.assertEqual(self.code_of_next_request(call), "CANCELLED")

    def test_raising_progress_callback_cancels(self):
        class Enough(Exception):
            pass

        def stop(progress):
            raise Enough(progress.iteration)

        def call():
            with self.assertRaises(Enough):
                slow_solve(self.client, progress=stop)

        self.assertEqual(self.code_of_next_request(call), "CANCELLED")

    def test_event_set_before_the_call(self):
        event = threading.Event()
        event.set()
        before = len(requests_logged(self.server))
        with self.assertRaises(gc.CancelledError):
            self.client.metric("planar2r", "kinetic", [0, 0], cancel=event)
        with self.assertRaises(gc.CancelledError):
            self.client.shoot(*PAPER["a"][:4], cancel=event)
        self.assertEqual(len(requests_logged(self.server)), before)  # nothing was sent

    def test_unset_event_changes_nothing(self):
        shot = self.client.shoot(*PAPER["a"][:4], cancel=threading.Event())
        self.assertTrue(shot.completed)
        self.client.shoot(*PAPER["a"][:4])  # the channel is still fine after the cancels


class MetricAndRobots(WithServer):
    def test_robots(self):
        robots = {r.name: r for r in self.client.robots()}
        self.assertEqual(robots["planar2r"].dof, 2)
        self.assertEqual(robots["planar2r"].link_lengths, (1.0, 1.0))
        self.assertEqual(len(robots["panda"].chain.joints), 7)

    def test_kinetic_metric_of_the_2r_arm(self):
        # Unit lengths and tip masses: M = [[3 + 2c, 1 + c], [1 + c, 1]], c = cos q2.
        def inertia(q2):
            c = math.cos(q2)
            return np.array([[3 + 2 * c, 1 + c], [1 + c, 1.0]])

        q = np.array([0.3, 0.7])
        m = self.client.metric("planar2r", "kinetic", q, include_derivatives=True)
        self.assertTrue(m.positive_definite)
        np.testing.assert_allclose(m.g, inertia(q[1]), atol=1e-13)
        np.testing.assert_allclose(m.g_inv @ m.g, np.eye(2), atol=1e-12)
        h = 1e-6  # ∂g/∂q by central differences of the closed form
        np.testing.assert_allclose(m.dg[0], np.zeros((2, 2)), atol=1e-13)
        np.testing.assert_allclose(m.dg[1], (inertia(q[1] + h) - inertia(q[1] - h)) / (2 * h),
                                   atol=1e-8)
        # Γ^i_jk = ½ g^il (∂_j g_lk + ∂_k g_lj - ∂_l g_jk)
        dg = m.dg
        gamma = 0.5 * np.einsum("il,jlk->ijk", m.g_inv, dg) \
            + 0.5 * np.einsum("il,klj->ijk", m.g_inv, dg) \
            - 0.5 * np.einsum("il,ljk->ijk", m.g_inv, dg)
        np.testing.assert_allclose(m.christoffel, gamma, atol=1e-12)
        np.testing.assert_allclose(m.end_effector[:2], [math.cos(0.3) + math.cos(1.0),
                                                        math.sin(0.3) + math.sin(1.0)],
                                   atol=1e-14)


class RoundRobin(unittest.TestCase):
    def test_requests_spread_over_two_servers(self):
        servers = [e2e.Server(), e2e.Server()]
        calls = 16
        try:
            target = ",".join(s.address for s in servers)
            with gc.GeodesicClient(target) as client:
                self.assertTrue(client.target.startswith("ipv4:"))
                for _ in range(calls):
                    self.assertTrue(client.shoot(*PAPER["a"][:4], samples=5).completed)
            deadline = time.time() + 30
            while time.time() < deadline:  # each server logs a request when its handler ends
                counts = [len(requests_logged(s)) for s in servers]
                if sum(counts) == calls:
                    break
                time.sleep(0.05)
            self.assertEqual(sum(counts), calls)
            self.assertTrue(all(n >= 3 for n in counts), counts)  # round-robin: about 8 each
        finally:
            for s in servers:
                s.stop()


class TlsAndToken(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory(prefix="geodesic-pyclient-tls-")
        d = cls.dir.name
        e2e.make_certs(d)
        cls.token_file = os.path.join(d, "token")
        with open(cls.token_file, "w") as f:
            f.write("py-token-7\n")
        cls.ca = os.path.join(d, "ca.crt")
        cls.server = e2e.Server("--tls-cert", os.path.join(d, "server.crt"),
                                "--tls-key", os.path.join(d, "server.key"),
                                "--auth-token-file", cls.token_file)

    @classmethod
    def tearDownClass(cls):
        cls.server.stop()
        cls.dir.cleanup()

    def test_token_and_token_file(self):
        for kwargs in ({"token": "py-token-7"}, {"token_file": self.token_file}):
            with self.subTest(**kwargs):
                with gc.GeodesicClient(self.server.address, tls_ca=self.ca, **kwargs) as c:
                    self.assertTrue(c.shoot(*PAPER["a"][:4]).completed)

    def test_server_name_override(self):
        with gc.GeodesicClient(self.server.address, tls_ca=self.ca, tls_server_name="localhost",
                               token="py-token-7") as c:
            self.assertEqual(len(c.robots()), 6)

    def test_missing_or_wrong_token(self):
        for token in (None, "wrong"):
            with self.subTest(token=token):
                with gc.GeodesicClient(self.server.address, tls_ca=self.ca, token=token) as c:
                    with self.assertRaises(gc.UnauthenticatedError):
                        c.shoot(*PAPER["a"][:4])

    def test_mutual_tls(self):
        d = self.dir.name
        key = ["-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes"]
        for args in (["req", *key, "-keyout", "client.key", "-out", "client.csr",
                      "-subj", "/CN=planner"],
                     ["x509", "-req", "-in", "client.csr", "-CA", "ca.crt", "-CAkey", "ca.key",
                      "-CAcreateserial", "-days", "2", "-out", "client.crt"]):
            subprocess.run(["openssl", *args], cwd=d, check=True, capture_output=True)
        server = e2e.Server("--tls-cert", os.path.join(d, "server.crt"),
                            "--tls-key", os.path.join(d, "server.key"), "--tls-client-ca", self.ca)
        try:
            with gc.GeodesicClient(server.address, tls_ca=self.ca,
                                   tls_cert=os.path.join(d, "client.crt"),
                                   tls_key=os.path.join(d, "client.key")) as c:
                self.assertTrue(c.shoot(*PAPER["a"][:4]).completed)
            with gc.GeodesicClient(server.address, tls_ca=self.ca) as c:  # no certificate
                with self.assertRaises(gc.GeodesicError):
                    c.robots(timeout=3)
            with self.assertRaises(ValueError):  # a certificate needs its key
                gc.GeodesicClient(server.address, tls_ca=self.ca,
                                  tls_cert=os.path.join(d, "client.crt"))
        finally:
            server.stop()

    def test_plaintext_is_refused(self):
        with gc.GeodesicClient(self.server.address, token="py-token-7") as c:
            with self.assertRaises(gc.GeodesicError) as caught:
                c.robots(timeout=3)
            self.assertIn(caught.exception.code.name, ("UNAVAILABLE", "DEADLINE_EXCEEDED"))


class Examples(WithServer):
    def run_example(self, name, *args):
        r = subprocess.run([sys.executable, os.path.join(SOURCE, "examples", name),
                            "--server", self.server.address, *args],
                           capture_output=True, text=True, timeout=300)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        return r.stdout

    def test_distance_matrix(self):
        with tempfile.TemporaryDirectory() as d:
            matrix_file = os.path.join(d, "m.csv")
            out = self.run_example("distance_matrix.py", "--count", "4", "--nodes", "16",
                                   "--csv", matrix_file)
            m = np.loadtxt(matrix_file, delimiter=",")
        self.assertEqual(m.shape, (4, 4))
        np.testing.assert_array_equal(m, m.T)
        self.assertTrue(np.all(np.diag(m) == 0) and np.all(m + np.eye(4) > 0))
        legs = [float(x) for x in re.findall(r"length (\S+), CONVERGED", out)]
        tour = float(re.search(r"tour [\d ]+: length (\S+)", out).group(1))
        self.assertEqual(len(legs), 3)
        self.assertAlmostEqual(sum(legs), tour, delta=1e-5)

    def test_plot_paper_case(self):
        with tempfile.TemporaryDirectory() as d:
            out = self.run_example("plot_paper_case.py", "--out", d)
            written = re.search(r"^wrote (\S+)$", out, re.MULTILINE).group(1)
            self.assertTrue(os.path.getsize(written) > 0)
        self.assertIn("solve: CONVERGED", out)


if __name__ == "__main__":
    CLI, SERVER = sys.argv[1], sys.argv[2]
    if ENV_FLAG not in os.environ:
        sys.exit(install_and_rerun(sys.argv[1:]))
    sys.path.insert(1, HERE)  # cli_e2e_test: the Server process wrapper and make_certs
    import cli_e2e_test as e2e
    import numpy as np
    import geodesic_client as gc
    import geodesic_client.channel  # noqa: F401 (gc.channel in Targets)
    import geodesic_client.errors  # noqa: F401 (gc.errors in the import check)
    e2e.CLI, e2e.SERVER = CLI, SERVER
    unittest.main(argv=[sys.argv[0]] + sys.argv[3:], verbosity=2)
