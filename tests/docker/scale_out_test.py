#!/usr/bin/python3
"""Scale-out: three geodesic_server processes on loopback behind one CLI target.

1. `geodesic solve --repeat 30` against a target naming all three servers: every request
   succeeds, every server serves a share (counted from its own JSON request log), and the
   per-server counts equal the CLI's per-peer tally.
2. The same run again; after the first requests, one server is stopped with SIGTERM. Every
   request still succeeds, and the requests after the stop are served by the other two.
   The CLI is paused (SIGSTOP) from the moment the stop is sent until the stopped server has
   exited, so that "after the stop" means the same thing however the machine schedules the two
   processes (the victim's signal thread can run tens of ms late on a loaded CI machine, and a
   request sent in that window would reach it legitimately).

usage: scale_out_test.py --server PATH --cli PATH
"""

import argparse
import collections
import json
import os
import pty
import re
import select
import signal
import subprocess
import sys
import tempfile
import time

REQUESTS = 30
STOP_AFTER = 8  # requests completed before one server is stopped in phase 2
# A solve takes milliseconds: the CLI paces its requests, so that the test sees the first
# STOP_AFTER lines long before the run could end (22 × 0.1 s of slack), however the machine is
# loaded.
SOLVE = ["solve", "--example", "a", "--nodes", "32", "--no-polish", "--samples", "11",
         "--progress", "off", "--deadline", "60", "--repeat-interval", "0.1"]


def fail(msg):
    print(f"SCALE-OUT TEST FAILED: {msg}", file=sys.stderr)
    sys.exit(1)


class Server:
    def __init__(self, binary, index, workdir):
        self.index = index
        self.log_path = os.path.join(workdir, f"server{index}.log")
        self.log = open(self.log_path, "w")
        self.proc = subprocess.Popen(
            [binary, "--listen", "127.0.0.1:0", "--log-format", "json",
             "--shutdown-grace-seconds", "10"],
            stdin=subprocess.DEVNULL, stdout=self.log, stderr=subprocess.STDOUT)
        self.port = None

    def events(self):
        out = []
        with open(self.log_path) as f:
            for line in f:
                line = line.strip()
                start = line.find("{")
                if start < 0:
                    continue
                try:
                    out.append(json.loads(line[start:]))
                except json.JSONDecodeError:
                    pass
        return out

    def wait_listening(self, timeout=30):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            for e in self.events():
                if e.get("event") == "listening" and int(e.get("port", 0)) > 0:
                    self.port = int(e["port"])
                    return
            if self.proc.poll() is not None:
                fail(f"server {self.index} exited with {self.proc.returncode}:\n"
                     + open(self.log_path).read())
            time.sleep(0.05)
        fail(f"server {self.index} did not log 'listening' within {timeout} s")

    def solves(self):
        """SolveTwoPoint request events this server logged."""
        return [e for e in self.events()
                if e.get("event") == "request" and "SolveTwoPoint" in str(e.get("rpc", ""))]

    def stop(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)

    def kill(self):
        if self.proc.poll() is None:
            self.proc.kill()
        self.proc.wait(timeout=30)
        self.log.close()


LINE = re.compile(r"^\[(\d+)/(\d+)\] peer (\S+) exit (\d+): (.*)$")


def parse_lines(text):
    rows = []
    for line in text.splitlines():
        m = LINE.match(line.strip())
        if m:
            rows.append({"i": int(m[1]), "peer": m[3], "exit": int(m[4]), "brief": m[5]})
    return rows


def port_of(peer):
    m = re.search(r":(\d+)$", peer)
    return int(m[1]) if m else None


def run_cli(cli, target, on_line=None, timeout=120):
    """Runs the CLI on a pseudo-terminal (so that it writes line by line) and calls
    on_line(proc, rows_so_far) after each completed line. Returns (exit code, all output)."""
    master, slave = pty.openpty()
    proc = subprocess.Popen([cli, *SOLVE, "--server", target, "--repeat", str(REQUESTS)],
                            stdin=subprocess.DEVNULL, stdout=slave, stderr=slave)
    os.close(slave)
    buf = b""
    end = time.monotonic() + timeout
    try:
        while True:
            if time.monotonic() > end:
                proc.kill()
                fail(f"CLI did not finish {REQUESTS} requests within {timeout} s:\n"
                     + buf.decode(errors="replace"))
            ready, _, _ = select.select([master], [], [], 0.5)
            if ready:
                try:
                    chunk = os.read(master, 65536)
                except OSError:  # EIO: the CLI closed the terminal
                    chunk = b""
                if not chunk:
                    break
                had = buf.count(b"\n")
                buf += chunk
                if on_line and buf.count(b"\n") > had:
                    on_line(proc, parse_lines(buf.decode(errors="replace")))
            elif proc.poll() is not None:
                break
        return proc.wait(timeout=30), buf.decode(errors="replace").replace("\r\n", "\n")
    finally:
        os.close(master)


def check_all_ok(rows, output, phase):
    if len(rows) != REQUESTS:
        fail(f"{phase}: expected {REQUESTS} request lines, got {len(rows)}:\n{output}")
    bad = [r for r in rows if r["exit"] != 0 or not r["brief"].startswith("OK")]
    if bad:
        fail(f"{phase}: {len(bad)} request(s) failed: {bad[:3]}\n{output}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--server", required=True)
    ap.add_argument("--cli", required=True)
    args = ap.parse_args()

    workdir = tempfile.mkdtemp(prefix="geodesic-scale-")
    servers = [Server(args.server, i, workdir) for i in range(3)]
    try:
        for s in servers:
            s.wait_listening()
        ports = [s.port for s in servers]
        target = ",".join(f"127.0.0.1:{p}" for p in ports)
        print(f"servers on ports {ports}; target {target}")

        # -- Phase 1: spread -------------------------------------------------------------
        t0 = time.monotonic()
        code, output = run_cli(args.cli, target)
        elapsed = time.monotonic() - t0
        rows = parse_lines(output)
        if code != 0:
            fail(f"phase 1: CLI exit {code}:\n{output}")
        check_all_ok(rows, output, "phase 1")
        time.sleep(0.2)  # the request line is logged as the call ends
        logged = [len(s.solves()) for s in servers]
        tally = collections.Counter(port_of(r["peer"]) for r in rows)
        print(f"phase 1: {REQUESTS} requests in {elapsed:.2f} s; per-server log counts "
              f"{logged}; CLI per-peer tally {[tally[p] for p in ports]}")
        if sum(logged) != REQUESTS:
            fail(f"phase 1: servers logged {sum(logged)} SolveTwoPoint requests, expected "
                 f"{REQUESTS}")
        for s, n in zip(servers, logged):
            if n == 0:
                fail(f"phase 1: server {s.index} (port {s.port}) got no request: {logged}")
            if tally[s.port] != n:
                fail(f"phase 1: server {s.index} logged {n} requests but the CLI saw "
                     f"{tally[s.port]} answered by port {s.port}")

        # -- Phase 2: one server stops mid-run --------------------------------------------
        victim = servers[2]
        stopped_at = []

        def on_line(cli_proc, rows_so_far):
            if not stopped_at and len(rows_so_far) >= STOP_AFTER:
                cli_proc.send_signal(signal.SIGSTOP)
                try:
                    victim.stop()
                    try:
                        victim.proc.wait(timeout=20)
                    except subprocess.TimeoutExpired:
                        fail(f"server {victim.index} did not exit within 20 s of SIGTERM")
                finally:
                    cli_proc.send_signal(signal.SIGCONT)
                stopped_at.append(len(rows_so_far))

        code, output = run_cli(args.cli, target, on_line)
        rows = parse_lines(output)
        if not stopped_at:
            fail("phase 2: the run ended before the stop could be sent")
        if code != 0:
            cancelled = [r for r in rows if r["exit"] != 0 and "CANCELLED" in r["brief"]
                         and port_of(r["peer"]) == victim.port]
            hint = ""
            if cancelled:
                hint = ("\nThe stopping server CANCELLED a call that reached it as it began to shut "
                        "down: gRPC's Server::Shutdown cancels calls not yet matched to a handler "
                        "(grpc/grpc#41785), and the client does not retry CANCELLED. Fixes: the "
                        "client retries CANCELLED too (every RPC here is read-only), or the "
                        "server reports NOT_SERVING for a lame-duck moment before Shutdown and "
                        "clients watch health (service config \"healthCheckConfig\").")
            fail(f"phase 2: CLI exit {code} after server {victim.index} stopped:\n{output}{hint}")
        check_all_ok(rows, output, "phase 2")
        if victim.proc.returncode != 0:
            fail(f"server {victim.index} exited {victim.proc.returncode} after SIGTERM, not 0")
        after = rows[stopped_at[0]:]
        # The request in flight when the signal arrived may still finish on the victim (it
        # drains); after that, only the survivors may answer.
        late = [r for r in after[1:] if port_of(r["peer"]) == victim.port]
        survivors = {s.port for s in servers[:2]}
        print(f"phase 2: server {victim.index} stopped after request {stopped_at[0]}; "
              f"{len(after)} requests after the stop, peers "
              f"{dict(collections.Counter(port_of(r['peer']) for r in after))}")
        if len(after) < 10:
            fail(f"phase 2: only {len(after)} requests ran after the stop; the run was too fast "
                 "for the test to mean anything")
        if late:
            fail(f"phase 2: {len(late)} requests answered by the stopped server: {late[:2]}")
        if {port_of(r["peer"]) for r in after[1:]} != survivors:
            fail(f"phase 2: after the stop, requests did not reach both survivors {survivors}")
        print("scale-out test: OK")
    finally:
        for s in servers:
            s.stop()
        for s in servers:
            try:
                s.proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                pass
            s.kill()


if __name__ == "__main__":
    main()
