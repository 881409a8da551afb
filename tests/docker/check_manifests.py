#!/usr/bin/python3
"""Checks docker/k8s/*.yaml, docker/compose.yaml and docker/Dockerfile for the deployment
properties the service relies on: gRPC health probes on the serving port, resources, a read-only
root filesystem, a numeric non-root user, a headless Service, a compose health check and
scalable replicas. With --server/--cli, the flags the manifests pass must appear in the
binaries' --help (so that a renamed flag breaks this test, not a deployment).

usage: check_manifests.py REPO_ROOT [--server PATH] [--cli PATH]
"""

import argparse
import glob
import json
import os
import re
import subprocess
import sys
import unittest

import yaml

GRPC_PORT = 50051
ARGS = None


def load_all(path):
    with open(path, encoding="utf-8") as f:
        return [doc for doc in yaml.safe_load_all(f) if doc is not None]


def dockerfile_instructions(path):
    """(INSTRUCTION, argument) pairs of the final stage, continuation lines joined."""
    with open(path, encoding="utf-8") as f:
        text = re.sub(r"\\\n", " ", f.read())
    stages = []
    for line in text.splitlines():
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        word, _, rest = line.partition(" ")
        word = word.upper()
        if word == "FROM":
            stages.append([])
        if stages:
            stages[-1].append((word, rest.strip()))
    return stages[-1]


def help_text(binary, *sub):
    out = subprocess.run([binary, *sub, "--help"], capture_output=True, text=True, timeout=30)
    return out.stdout + out.stderr


def flag_names(argv):
    return [a.split("=", 1)[0] for a in argv if a.startswith("--")]


class Manifests(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        root = ARGS.repo_root
        cls.k8s = {}
        for path in sorted(glob.glob(os.path.join(root, "docker", "k8s", "*.yaml"))):
            for doc in load_all(path):
                cls.k8s.setdefault(doc["kind"], []).append(doc)
        cls.compose = load_all(os.path.join(root, "docker", "compose.yaml"))[0]
        cls.dockerfile = dockerfile_instructions(os.path.join(root, "docker", "Dockerfile"))

    # -- Kubernetes -------------------------------------------------------------------------
    def deployment(self):
        self.assertIn("Deployment", self.k8s, "no Deployment in docker/k8s")
        (dep,) = self.k8s["Deployment"]
        self.assertEqual(dep["apiVersion"], "apps/v1")
        return dep

    def container(self):
        containers = self.deployment()["spec"]["template"]["spec"]["containers"]
        self.assertEqual(len(containers), 1)
        return containers[0]

    def test_selector_matches_pod_labels(self):
        spec = self.deployment()["spec"]
        labels = spec["template"]["metadata"]["labels"]
        for k, v in spec["selector"]["matchLabels"].items():
            self.assertEqual(labels.get(k), v, f"selector label {k}")

    def test_probes_are_grpc_on_serving_port(self):
        c = self.container()
        ports = {p["containerPort"] for p in c["ports"]}
        self.assertIn(GRPC_PORT, ports)
        for probe in ("readinessProbe", "livenessProbe"):
            self.assertIn(probe, c)
            self.assertEqual(c[probe].get("grpc", {}).get("port"), GRPC_PORT,
                             f"{probe} must be a native grpc probe on {GRPC_PORT}")
            self.assertNotIn("exec", c[probe])
            self.assertNotIn("httpGet", c[probe])

    def test_resources(self):
        res = self.container()["resources"]
        for kind in ("requests", "limits"):
            for r in ("cpu", "memory"):
                self.assertIn(r, res.get(kind, {}), f"resources.{kind}.{r}")

    def test_security_context(self):
        pod = self.deployment()["spec"]["template"]["spec"].get("securityContext", {})
        sc = self.container()["securityContext"]
        self.assertIs(sc.get("readOnlyRootFilesystem"), True)
        self.assertIs(sc.get("allowPrivilegeEscalation"), False)
        self.assertIs(sc.get("runAsNonRoot", pod.get("runAsNonRoot")), True)
        uid = sc.get("runAsUser", pod.get("runAsUser"))
        self.assertIsInstance(uid, int, "runAsUser must be numeric")
        self.assertGreater(uid, 0)
        user = dict(self.dockerfile).get("USER", "")
        self.assertEqual(user.split(":")[0], str(uid),
                         "Dockerfile USER and the Deployment's runAsUser differ")

    def test_grace_covers_pre_stop(self):
        spec = self.deployment()["spec"]["template"]["spec"]
        pre = self.container().get("lifecycle", {}).get("preStop", {}).get("exec", {})
        pause = int(pre["command"][-1]) if pre else 0
        self.assertGreater(spec.get("terminationGracePeriodSeconds", 30), pause)

    def test_headless_service_selects_pods(self):
        self.assertIn("Service", self.k8s, "no Service in docker/k8s")
        (svc,) = self.k8s["Service"]
        self.assertEqual(svc["spec"].get("clusterIP"), "None", "the Service must be headless")
        labels = self.deployment()["spec"]["template"]["metadata"]["labels"]
        for k, v in svc["spec"]["selector"].items():
            self.assertEqual(labels.get(k), v, f"Service selector {k}")
        (port,) = svc["spec"]["ports"]
        self.assertEqual(port["port"], GRPC_PORT)
        names = {p.get("name") for p in self.container()["ports"]}
        self.assertTrue(port["targetPort"] == GRPC_PORT or port["targetPort"] in names)

    # -- Compose ----------------------------------------------------------------------------
    def service(self):
        return self.compose["services"]["geodesic"]

    def test_compose_healthcheck_uses_health_subcommand(self):
        test = self.service()["healthcheck"]["test"]
        self.assertEqual(test[0], "CMD")
        self.assertIn("health", test)

    def test_compose_scales(self):
        s = self.service()
        self.assertNotIn("container_name", s, "a fixed container_name prevents --scale")
        for p in s["ports"]:
            parts = str(p).split(":")
            host_port = parts[-2] if len(parts) >= 2 else ""
            self.assertEqual(host_port, "", f"fixed host port in '{p}' prevents --scale")
            self.assertEqual(parts[-1], str(GRPC_PORT))

    def test_compose_stops_gracefully(self):
        s = self.service()
        self.assertEqual(s.get("stop_signal"), "SIGTERM")
        self.assertRegex(str(s.get("stop_grace_period", "")), r"^\d+s$")
        self.assertIs(s.get("read_only"), True)

    # -- Dockerfile -------------------------------------------------------------------------
    def test_dockerfile_runtime_stage(self):
        d = dict(self.dockerfile)
        self.assertEqual(d.get("STOPSIGNAL"), "SIGTERM")
        self.assertTrue(d.get("ENTRYPOINT", "").startswith("["), "ENTRYPOINT must be exec form")
        self.assertIn("health", d.get("HEALTHCHECK", ""))
        self.assertRegex(d.get("USER", ""), r"^\d+(:\d+)?$", "USER must be numeric")

    # -- Flags against the binaries ---------------------------------------------------------
    def test_server_flags_exist(self):
        if not ARGS.server:
            self.skipTest("no --server binary given")
        text = help_text(ARGS.server)
        argv = list(self.container().get("args", [])) + list(self.service().get("command", []))
        for flag in flag_names(argv):
            self.assertIn(flag, text, f"geodesic_server --help does not know {flag}")
        env = [e["name"] for e in self.container().get("env", [])]
        env += list(self.service().get("environment", {}))
        for name in env:
            self.assertIn(name, text, f"geodesic_server --help does not mention {name}")

    def test_healthcheck_flags_exist(self):
        if not ARGS.cli:
            self.skipTest("no --cli binary given")
        checks = [self.service()["healthcheck"]["test"][1:]]
        checks.append(json.loads(dict(self.dockerfile)["HEALTHCHECK"].split("CMD", 1)[1]))
        text = help_text(ARGS.cli, "health")
        for argv in checks:
            self.assertEqual(argv[1], "health")
            for flag in flag_names(argv):
                self.assertIn(flag, text, f"geodesic health --help does not know {flag}")

    # -- TLS and token overlays (compose.secure.yaml, k8s/secure/) --------------------------
    def secure_compose(self):
        return load_all(os.path.join(ARGS.repo_root, "docker", "compose.secure.yaml"))[0]

    def secure_patch(self):
        path = os.path.join(ARGS.repo_root, "docker", "k8s", "secure", "deployment-patch.yaml")
        return load_all(path)[0]["spec"]["template"]["spec"]

    def test_secure_compose_mounts_every_secret_it_names(self):
        c = self.secure_compose()
        declared = set(c["secrets"])
        for name in ("geodesic", "cli"):
            svc = c["services"][name]
            for secret in svc["secrets"]:
                self.assertIn(secret, declared)
            for var, value in svc["environment"].items():
                if str(value).startswith("/run/secrets/"):
                    self.assertIn(value.rsplit("/", 1)[1], svc["secrets"], var)

    def test_secure_k8s_mounts_secrets_read_only(self):
        pod = self.secure_patch()
        volumes = {v["name"]: v for v in pod["volumes"]}
        container = pod["containers"][0]
        mounts = {m["name"]: m for m in container["volumeMounts"]}
        self.assertEqual(set(volumes), set(mounts))
        for name, m in mounts.items():
            self.assertIs(m.get("readOnly"), True, name)
            self.assertIn("secretName", volumes[name]["secret"])
        for e in container["env"]:
            self.assertTrue(any(e["value"].startswith(m["mountPath"] + "/")
                                for m in mounts.values()), e["name"])
        k = os.path.join(ARGS.repo_root, "docker", "k8s", "secure", "kustomization.yaml")
        self.assertIn("deployment-patch.yaml",
                      [p["path"] for p in load_all(k)[0]["patches"]])

    def test_secure_flags_exist(self):
        if not ARGS.server or not ARGS.cli:
            self.skipTest("needs --server and --cli binaries")
        server_help = help_text(ARGS.server)
        c = self.secure_compose()
        names = list(c["services"]["geodesic"]["environment"])
        names += [e["name"] for e in self.secure_patch()["containers"][0]["env"]]
        for name in names:
            self.assertIn(name, server_help, f"geodesic_server --help does not mention {name}")
        cli_help = help_text(ARGS.cli, "solve")
        for name in c["services"]["cli"]["environment"]:
            self.assertIn(name, cli_help, f"geodesic solve --help does not mention {name}")
        checks = [c["services"]["geodesic"]["healthcheck"]["test"][1:]]
        container = self.secure_patch()["containers"][0]
        for probe in ("readinessProbe", "livenessProbe", "startupProbe"):
            checks.append(container[probe]["exec"]["command"])
        health_help = help_text(ARGS.cli, "health")
        for argv in checks:
            self.assertEqual(argv[1], "health")
            for flag in flag_names(argv):
                self.assertIn(flag, health_help, f"geodesic health --help does not know {flag}")


def main():
    global ARGS
    parser = argparse.ArgumentParser()
    parser.add_argument("repo_root")
    parser.add_argument("--server")
    parser.add_argument("--cli")
    ARGS, rest = parser.parse_known_args()
    unittest.main(argv=[sys.argv[0], "-v", *rest])


if __name__ == "__main__":
    main()
