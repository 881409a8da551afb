#!/usr/bin/python3
"""A planner outside C++: Python (Debian's python3-grpcio) against a real geodesic_server.

Starts the server on a free loopback port (port 0, read back from its "listening" log line),
calls both streaming RPCs and checks the answers against independent truths, checks a
validation error's google.rpc.BadRequest, health and reflection, then sends SIGTERM and
checks a clean exit 0 with one logged "request" line per call.

Usage: test_python_client.py --server PATH/geodesic_server --stubs DIR
"""

import argparse
import json
import math
import os
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest

ARGS = None


def load_stubs(stubs_dir):
    sys.path.insert(0, stubs_dir)
    global pb, pb_grpc, status_pb2, error_details_pb2, health_pb2, health_pb2_grpc
    global reflection_pb2, reflection_pb2_grpc, grpc, descriptor_pb2
    import grpc
    from google.protobuf import descriptor_pb2
    from geodesic.v1 import geodesic_pb2 as pb
    from geodesic.v1 import geodesic_pb2_grpc as pb_grpc
    from google.rpc import status_pb2, error_details_pb2
    # Generated relative to grpc/ so as not to shadow the grpc package itself.
    from health.v1 import health_pb2, health_pb2_grpc
    from reflection.v1alpha import reflection_pb2, reflection_pb2_grpc


class Server:
    """A geodesic_server process on 127.0.0.1:<free port>, JSON logs collected."""

    def __init__(self, binary, *extra):
        self.proc = subprocess.Popen(
            [binary, "--listen", "127.0.0.1:0", "--log-format", "json",
             "--shutdown-grace-seconds", "5", *extra],
            stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True)
        self.lines = []
        self.port = None
        ready = threading.Event()

        def pump():
            for line in self.proc.stderr:
                self.lines.append(line)
                event = json.loads(line)  # every line must be valid JSON
                if event.get("event") == "listening":
                    self.port = event["port"]
                    ready.set()
            ready.set()

        self.thread = threading.Thread(target=pump, daemon=True)
        self.thread.start()
        if not ready.wait(20) or self.port is None:
            self.proc.kill()
            raise RuntimeError("server did not start: " + "".join(self.lines))
        self.target = "127.0.0.1:%d" % self.port

    def events(self, name):
        return [json.loads(l) for l in self.lines if json.loads(l).get("event") == name]


def paper_2r(kind):
    r = pb.ShootRequest()
    r.robot.builtin_name = "planar2r"
    r.metric.kind = kind
    r.q0.extend([math.pi / 6, 2 * math.pi / 3])
    r.qd0.extend([1.0, 1.0])
    r.t_final = 1.0
    r.sampling.count = 101
    r.batch_size = 16
    return r


def fk_2r(q):
    return (math.cos(q[0]) + math.cos(q[0] + q[1]), math.sin(q[0]) + math.sin(q[0] + q[1]))


def collect(stream):
    samples, summary, progress = [], None, 0
    for message in stream:
        kind = message.WhichOneof("payload")
        if kind == "samples":
            assert summary is None, "samples after the summary"
            assert message.samples.first_index == len(samples)
            samples.extend(message.samples.samples)
        elif kind == "progress":
            assert not samples, "progress after samples"
            progress += 1
        elif kind == "summary":
            summary = message.summary
    return samples, summary, progress


class PythonClientTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = Server(ARGS.server)
        cls.channel = grpc.insecure_channel(cls.server.target)
        cls.stub = pb_grpc.GeodesicServiceStub(cls.channel)
        cls.calls = 0

    @classmethod
    def tearDownClass(cls):
        cls.channel.close()
        if cls.server.proc.poll() is None:
            cls.server.proc.kill()

    def test_1_shoot_arc_length_is_a_straight_line(self):
        # Under the arc-length metric the end effector moves on a straight line at constant
        # speed (brief); the stream's ee must also be the arm's forward kinematics.
        samples, summary, _ = collect(self.stub.Shoot(
            paper_2r(pb.METRIC_KIND_ARC_LENGTH), timeout=30))
        type(self).calls += 1
        self.assertEqual(summary.outcome, pb.SHOOT_OUTCOME_COMPLETED)
        self.assertEqual(len(samples), 101)
        p0 = (samples[0].ee.x, samples[0].ee.y)
        p1 = (samples[-1].ee.x, samples[-1].ee.y)
        dx, dy = p1[0] - p0[0], p1[1] - p0[1]
        norm = math.hypot(dx, dy)
        for s in samples:
            x, y = fk_2r(s.q)
            self.assertAlmostEqual(s.ee.x, x, places=12)
            self.assertAlmostEqual(s.ee.y, y, places=12)
            # distance from the chord, and arc position proportional to t
            cross = ((s.ee.x - p0[0]) * dy - (s.ee.y - p0[1]) * dx) / norm
            self.assertLess(abs(cross), 1e-8)
            along = ((s.ee.x - p0[0]) * dx + (s.ee.y - p0[1]) * dy) / norm
            self.assertAlmostEqual(along, norm * s.t, delta=1e-8)
            self.assertAlmostEqual(s.speed_sq, samples[0].speed_sq, delta=1e-8)

    def test_2_two_point_lands_on_target_and_beats_baseline(self):
        r = pb.SolveTwoPointRequest()
        r.robot.builtin_name = "planar2r"
        r.metric.kind = pb.METRIC_KIND_KINETIC
        r.q0.extend([math.pi / 6, 2 * math.pi / 3])
        r.q1.extend([math.pi / 2, math.pi / 4])
        r.nodes = 32
        r.time_scaling.duration = 1.0
        r.sampling.count = 41
        r.report_progress = True
        samples, summary, progress = collect(self.stub.SolveTwoPoint(r, timeout=60))
        type(self).calls += 1
        self.assertEqual(summary.outcome, pb.TWO_POINT_OUTCOME_CONVERGED, summary.message)
        self.assertGreaterEqual(progress, 1)
        self.assertEqual(len(samples), 41)
        for j in range(2):
            self.assertAlmostEqual(samples[0].q[j], r.q0[j], places=12)
            self.assertAlmostEqual(samples[-1].q[j], summary.q1_target[j], places=8)
        self.assertLessEqual(summary.length, summary.baseline.length)
        self.assertAlmostEqual(summary.energy, summary.length ** 2 / 2, delta=1e-6)
        self.assertEqual(len(summary.baseline.ee_path), len(summary.baseline.path))
        # Re-shoot the answer as an initial-value problem from (q0, v0): it must land on the
        # target (the BVP/IVP consistency check, through the public API only).
        shoot = pb.ShootRequest()
        shoot.robot.builtin_name = "planar2r"
        shoot.metric.kind = pb.METRIC_KIND_KINETIC
        shoot.q0.extend(r.q0)
        shoot.qd0.extend(summary.v0)
        shoot.sampling.count = 2
        end, shoot_summary, _ = collect(self.stub.Shoot(shoot, timeout=30))
        type(self).calls += 1
        self.assertEqual(shoot_summary.outcome, pb.SHOOT_OUTCOME_COMPLETED)
        for j in range(2):
            self.assertAlmostEqual(end[-1].q[j], summary.q1_target[j], delta=1e-6)

    def test_3_validation_error_names_the_field(self):
        r = paper_2r(pb.METRIC_KIND_KINETIC)
        r.q0[1] = float("nan")
        with self.assertRaises(grpc.RpcError) as caught:
            list(self.stub.Shoot(r, timeout=10))
        type(self).calls += 1
        error = caught.exception
        self.assertEqual(error.code(), grpc.StatusCode.INVALID_ARGUMENT)
        details = dict(error.trailing_metadata()).get("grpc-status-details-bin")
        self.assertIsNotNone(details)
        rich = status_pb2.Status.FromString(details)
        bad = error_details_pb2.BadRequest()
        self.assertTrue(rich.details[0].Unpack(bad))
        self.assertEqual(bad.field_violations[0].field, "q0[1]")
        self.assertEqual(bad.field_violations[0].description, "is NaN")

    def test_4_health_and_reflection(self):
        health = health_pb2_grpc.HealthStub(self.channel)
        for service in ("", "geodesic.v1.GeodesicService"):
            response = health.Check(health_pb2.HealthCheckRequest(service=service), timeout=5)
            self.assertEqual(response.status, health_pb2.HealthCheckResponse.SERVING)
        reflection = reflection_pb2_grpc.ServerReflectionStub(self.channel)
        request = reflection_pb2.ServerReflectionRequest(
            file_containing_symbol="geodesic.v1.GeodesicService")
        response = next(reflection.ServerReflectionInfo(iter([request]), timeout=5))
        files = [descriptor_pb2.FileDescriptorProto.FromString(b)
                 for b in response.file_descriptor_response.file_descriptor_proto]
        services = [s for f in files if f.package == "geodesic.v1" for s in f.service]
        self.assertEqual([m.name for m in services[0].method],
                         ["Shoot", "SolveTwoPoint", "SolveTwoPointBatch", "EvaluateMetric",
                          "ListRobots"])

    def test_9_sigterm_drains_and_exits_zero(self):
        proc = self.server.proc
        proc.send_signal(signal.SIGTERM)
        self.assertEqual(proc.wait(timeout=20), 0)
        self.server.thread.join(5)
        self.assertEqual(len(self.server.events("shutdown_started")), 1)
        self.assertEqual(len(self.server.events("shutdown_complete")), 1)
        requests = self.server.events("request")
        self.assertEqual(len(requests), type(self).calls)  # one line per RPC (health excluded)
        for event in requests:
            for key in ("rpc", "peer", "code", "duration_ms"):
                self.assertIn(key, event)


class PythonTlsTokenTest(unittest.TestCase):
    """A Python planner against a TLS server that needs a bearer token: a CA and a server
    certificate made with openssl for this run; the token in the call metadata."""

    TOKEN = "python-token-7"

    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory(prefix="geodesic-py-tls-")
        d = cls.dir.name
        key = ["-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes"]
        def ossl(*args):
            subprocess.run(["openssl", *args], cwd=d, check=True, capture_output=True)
        ossl("req", "-x509", *key, "-keyout", "ca.key", "-out", "ca.crt", "-days", "2",
             "-subj", "/CN=py-test-ca")
        ossl("req", *key, "-keyout", "server.key", "-out", "server.csr", "-subj", "/CN=localhost")
        with open(os.path.join(d, "server.ext"), "w") as f:
            f.write("subjectAltName=IP:127.0.0.1,DNS:localhost\n")
        ossl("x509", "-req", "-in", "server.csr", "-CA", "ca.crt", "-CAkey", "ca.key",
             "-CAcreateserial", "-days", "2", "-out", "server.crt", "-extfile", "server.ext")
        with open(os.path.join(d, "token"), "w") as f:
            f.write(cls.TOKEN)
        cls.server = Server(ARGS.server, "--tls-cert", os.path.join(d, "server.crt"),
                            "--tls-key", os.path.join(d, "server.key"),
                            "--auth-token-file", os.path.join(d, "token"))
        with open(os.path.join(d, "ca.crt"), "rb") as f:
            credentials = grpc.ssl_channel_credentials(root_certificates=f.read())
        cls.channel = grpc.secure_channel(cls.server.target, credentials)
        cls.stub = pb_grpc.GeodesicServiceStub(cls.channel)

    @classmethod
    def tearDownClass(cls):
        cls.channel.close()
        cls.server.proc.send_signal(signal.SIGTERM)
        cls.server.proc.wait(timeout=20)
        cls.dir.cleanup()

    def shoot(self, metadata=None, stub=None):
        return list((stub or self.stub).Shoot(paper_2r(pb.METRIC_KIND_KINETIC),
                                              metadata=metadata, timeout=20))

    def test_token_over_tls(self):
        messages = self.shoot([("authorization", "Bearer " + self.TOKEN)])
        self.assertEqual(messages[-1].summary.outcome, pb.SHOOT_OUTCOME_COMPLETED)
        self.assertEqual(messages[-1].summary.sample_count, 101)

    def test_missing_or_wrong_token_is_unauthenticated(self):
        for metadata in (None, [("authorization", "Bearer nope")]):
            with self.assertRaises(grpc.RpcError) as caught:
                self.shoot(metadata)
            self.assertEqual(caught.exception.code(), grpc.StatusCode.UNAUTHENTICATED)
            self.assertIn("authorization: Bearer", caught.exception.details())

    def test_health_is_open(self):
        health = health_pb2_grpc.HealthStub(self.channel)
        response = health.Check(health_pb2.HealthCheckRequest(service=""), timeout=5)
        self.assertEqual(response.status, health_pb2.HealthCheckResponse.SERVING)

    def test_plaintext_client_is_refused(self):
        with grpc.insecure_channel(self.server.target) as plaintext:
            with self.assertRaises(grpc.RpcError) as caught:
                self.shoot([("authorization", "Bearer " + self.TOKEN)],
                           pb_grpc.GeodesicServiceStub(plaintext))
            self.assertEqual(caught.exception.code(), grpc.StatusCode.UNAVAILABLE)


def main():
    global ARGS
    parser = argparse.ArgumentParser()
    parser.add_argument("--server", required=True)
    parser.add_argument("--stubs", required=True)
    ARGS, rest = parser.parse_known_args()
    load_stubs(ARGS.stubs)
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)


if __name__ == "__main__":
    main()
