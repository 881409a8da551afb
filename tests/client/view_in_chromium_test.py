#!/usr/bin/python3
"""The 3-D view (shoot/solve --view, geodesic view) made by the real CLI against a real server,
opened in headless Chromium (WebGL on SwiftShader) over the DevTools protocol.

Usage: view_in_chromium_test.py GEODESIC_CLI GEODESIC_SERVER [unittest args]

  - every page loads without console errors or warnings and without a network request (only
    the file itself and the blob URL three.js is loaded from), with the network emulated
    offline and every host unresolvable;
  - the canvas is not blank; at the first and the last sample the arm is drawn at different
    pixels, each of them inside the capsules the page's own projection of the chain points
    gives, and every chain point's pixel is the arm's;
  - moving the slider to sample k puts the drawn end effector (the only magenta pixels) within
    2 px of the projection of sample k's end effector;
  - the page's JSON equals the CLI's CSV of the same answer exactly (t, q, qd, qdd, x, y, z,
    speed: every double to the last bit);
  - a scene's obstacles are drawn: hiding one changes pixels inside its projected bounding box
    only, and showing it again restores the image exactly;
  - collision spheres (synthetic geometry written by the Python package's writer, with rotated
    body frames) are drawn where p + R(q)·c projects, and a clearance is summarized and marked
    between its two points;
  - play advances time at the trajectory's own rate and loops;
  - a 401-sample Panda answer's page stays below PAGE_LIMIT bytes.

Also `geodesic view`'s errors: a bad scene file (exit 2, the field named), a server error (3), an
unwritable output (6). Needs Debian's chromium, python3-pil and python3-numpy (.ci/deps.sh);
without chromium the browser part is skipped (exit code 77, CTest's SKIP) after the rest ran.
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
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.normpath(os.path.join(HERE, "..", "..", "client", "python")))
from cli_e2e_test import Server  # noqa: E402  (the same server start-up as the e2e tests)

CLI = SERVER = None
SKIP = 77
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
PAGE_LIMIT = 1_500_000  # bytes, for a 401-sample Panda answer (README: "The 3-D view")
DATA = re.compile(r'<script type="application/json" id="geodesic-view-data">(.*?)</script>',
                  re.S)

PANDA = ["--robot", "panda", "--metric", "kinetic", "--q0", "0,-0.6,0,-2.2,0,1.6,0.8",
         "--q1", "1.3,-0.1,0.5,-1.5,0.4,2.0,1.6"]
SCENE = {"obstacles": [
    {"id": "shelf", "box": {"center": {"x": 0.55, "y": 0.35, "z": 0.25},
                            "orientation": {"w": 0.9659258262890683, "z": 0.25881904510283},
                            "half_extents": [0.12, 0.2, 0.25]}},
    {"id": "lamp", "sphere": {"center": {"x": -0.35, "y": 0.4, "z": 0.75}, "radius": 0.1}},
    {"id": "pole", "capsule": {"a": {"x": 0.3, "y": -0.45, "z": 0.0},
                               "b": {"x": 0.3, "y": -0.45, "z": 0.8}, "radius": 0.04}},
    {"id": "table", "half_space": {"point": {"z": -0.02}, "normal": {"z": 1}}}],
    "margin": 0.02}
PANDA_Q = "0.4,-0.3,0.1,-2.0,0.2,1.8,0.9"

READY = ("new Promise((resolve, reject) => {"
         " if (window.geodesicView) resolve(true);"
         " window.addEventListener('geodesic-view-ready', () => resolve(true));"
         " setTimeout(() => reject(new Error('the view did not get ready in 60 s')), 60000); })")


def page_data(path):
    with open(path, encoding="utf-8") as f:
        return json.loads(DATA.search(f.read()).group(1))


def image(png):
    from PIL import Image
    with Image.open(io.BytesIO(png)) as im:
        return im.convert("RGB")


def changed(a, b, threshold=8):
    """(xs, ys) of the pixels that differ between two equally sized images."""
    import numpy as np
    d = np.abs(np.asarray(a, dtype=int) - np.asarray(b, dtype=int)).max(axis=2)
    ys, xs = np.nonzero(d > threshold)
    return xs, ys


def distance_to_segments(xs, ys, segments):
    """Per pixel, min over segments of (distance to the segment − its allowance)."""
    import numpy as np
    px = np.stack([xs, ys], axis=1).astype(float)
    best = np.full(len(px), np.inf)
    for (a, b, allowance) in segments:
        a, b = np.asarray(a, float), np.asarray(b, float)
        ab = b - a
        t = np.clip(((px - a) @ ab) / max(ab @ ab, 1e-12), 0.0, 1.0)
        d = np.linalg.norm(px - (a + t[:, None] * ab), axis=1) - allowance
        best = np.minimum(best, d)
    return best


class ViewCommand(unittest.TestCase):
    """`geodesic view` and --view refusing what they cannot draw (no browser needed)."""

    @classmethod
    def setUpClass(cls):
        cls.server = Server()
        cls.dir = tempfile.TemporaryDirectory(prefix="view_errors_")

    @classmethod
    def tearDownClass(cls):
        cls.server.stop()
        cls.dir.cleanup()

    def run_cli(self, *args):
        return subprocess.run([CLI, *args, "--server", self.server.address], capture_output=True,
                              text=True, timeout=120)

    def test_bad_scene_file_is_a_usage_error_naming_the_field(self):
        path = os.path.join(self.dir.name, "bad.json")
        with open(path, "w") as f:
            json.dump({"obstacles": [{"id": "shelf", "box": {"half_extents": [0.1, -0.2, 0.3]}}]},
                      f)
        r = self.run_cli("view", "--robot", "panda", "--q", PANDA_Q, "--scene", path, "--out",
                         os.path.join(self.dir.name, "never.html"))
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("bad.json: obstacles[0].box.half_extents[1] = -0.2: must be finite and > 0",
                      r.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.dir.name, "never.html")))

    def test_server_error_and_unwritable_output(self):
        out = os.path.join(self.dir.name, "v.html")
        r = self.run_cli("view", "--robot", "panda", "--q", "0,0", "--out", out)
        self.assertEqual(r.returncode, 3, r.stderr)
        self.assertIn("INVALID_ARGUMENT", r.stderr)
        r = self.run_cli("view", "--robot", "panda", "--q", PANDA_Q, "--out",
                         "/nonexistent-dir/v.html")
        self.assertEqual(r.returncode, 6, r.stderr)
        self.assertIn("cannot write /nonexistent-dir/v.html", r.stderr)
        r = self.run_cli("shoot", "--example", "a", "--view", "/nonexistent-dir/v.html")
        self.assertEqual(r.returncode, 6, r.stderr)
        r = subprocess.run([CLI, "view", "--robot", "panda", "--q", PANDA_Q], capture_output=True,
                           text=True, timeout=60)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("--out", r.stderr)


@unittest.skipIf(CHROMIUM is None, "chromium is not installed")
class View(unittest.TestCase):
    """One server, one browser, the pages made once."""

    @classmethod
    def setUpClass(cls):
        from chromium_cdp import Browser
        cls.server = Server()
        cls.dir = tempfile.TemporaryDirectory(prefix="view_")
        cls.browser = Browser(CHROMIUM)
        cls.pages = {}
        cls.csv = cls.cli("solve", *PANDA, "--samples", "401", "--format", "csv",
                          "--view", cls.path("panda"))
        cls.cli("shoot", "--example", "a", "--view", cls.path("planar"))
        with open(cls.path("scene", ".json"), "w") as f:
            json.dump(SCENE, f)
        out = cls.cli("view", "--robot", "panda", "--q", PANDA_Q, "--scene",
                      cls.path("scene", ".json"), "--out", cls.path("scene"))
        assert "view written to " + cls.path("scene") in out, out

    @classmethod
    def tearDownClass(cls):
        cls.browser.close()
        cls.server.stop()
        cls.dir.cleanup()

    @classmethod
    def path(cls, name, ext=".html"):
        return os.path.join(cls.dir.name, name + ext)

    @classmethod
    def cli(cls, *args):
        r = subprocess.run([CLI, *args, "--server", cls.server.address], capture_output=True,
                           text=True, timeout=600)
        assert r.returncode == 0, "%s\n%s\n%s" % (args, r.stdout[-2000:], r.stderr[-2000:])
        return r.stdout

    def open(self, name, path=None, fragment="#test"):
        """The page in a tab, drawn and ready (one tab per name, reused); #test: the fixed
        800 × 560 canvas."""
        if name not in self.pages:
            t0 = time.monotonic()
            page = self.browser.open("file://" + (path or self.path(name)) + fragment)
            page.evaluate(READY)
            page.ready_seconds = time.monotonic() - t0
            self.pages[name] = page
        page = self.pages[name]
        page.send("Page.bringToFront")  # a background tab draws no frames (nor screenshots)
        return page

    def shot(self, page):
        rect = page.evaluate("geodesicView.canvasRect()")
        self.assertEqual((rect["width"], rect["height"]), (800, 560))
        return image(page.screenshot(clip=rect))

    def js(self, page, code):
        return page.evaluate("(() => { %s })()" % code)

    # ---------------------------------------------------------------------------------------

    def test_loads_offline_without_errors(self):
        for name in ("panda", "planar", "scene"):
            with self.subTest(page=name):
                page = self.open(name)
                self.js(page, "geodesicView.setSample(0);")
                self.assertEqual(page.errors(), [])
                self.assertEqual([t for kind, t in page.console if kind == "warning"], [])
                url = "file://" + self.path(name)
                others = [u for u in page.requests
                          if u.split("#")[0] != url and not u.startswith("blob:")]
                self.assertEqual(others, [], "the page asked the network")
                self.assertEqual(self.js(page, "return geodesicView.threeRevision;"), "170")

    def test_canvas_is_not_blank(self):
        import numpy as np
        for name in ("panda", "planar", "scene"):
            with self.subTest(page=name):
                a = np.asarray(self.shot(self.open(name)))
                drawn = np.count_nonzero((a != 255).any(axis=2))
                self.assertGreater(drawn, 0.05 * a.shape[0] * a.shape[1])

    def arm_pixels(self, page, k):
        """The pixels the arm layer draws at sample k, and the capsules it should fill."""
        self.js(page, "geodesicView.setSample(%d);" % k)
        full = self.shot(page)
        self.js(page, "geodesicView.setLayerVisible('arm', false);")
        bare = self.shot(page)
        self.js(page, "geodesicView.setLayerVisible('arm', true);")
        geometry = self.js(page, """
            const v = geodesicView, pts = v.data.samples.chain[%d];
            return pts.map((p) => [v.project(p), v.pixelRadius(p, v.armRadius)]);""" % k)
        return full, bare, geometry

    def test_arm_drawn_where_the_chain_points_project(self):
        import numpy as np
        page = self.open("panda")
        n = self.js(page, "return geodesicView.sampleCount;")
        footprints = []
        for k in (0, n - 1):
            full, bare, points = self.arm_pixels(page, k)
            xs, ys = changed(full, bare)
            self.assertGreater(len(xs), 500, "sample %d: the arm is not drawn" % k)
            segments = [(points[i][0], points[i + 1][0],
                         max(points[i][1], points[i + 1][1]) + 3.0)
                        for i in range(len(points) - 1)]
            outside = distance_to_segments(xs, ys, segments) > 0
            self.assertEqual(int(outside.sum()), 0, "sample %d: arm pixels outside its capsules"
                             " (first %s)" % (k, list(zip(xs[outside], ys[outside]))[:5]))
            # Every chain point but the end effector (under its marker) shows the arm.
            mask = np.zeros((560, 800), bool)
            mask[ys, xs] = True
            for (x, y), _ in points[:-1]:
                self.assertTrue(mask[int(round(y)), int(round(x))],
                                "sample %d: no arm at its chain point (%.1f, %.1f)" % (k, x, y))
            footprints.append(mask)
        a, b = footprints
        self.assertGreater((a ^ b).sum(), 0.3 * (a | b).sum(), "the arm does not move")

    def test_slider_puts_the_end_effector_at_its_projection(self):
        import numpy as np
        page = self.open("panda")
        n = self.js(page, "return geodesicView.sampleCount;")
        for k in (0, n // 4, n // 2, 3 * n // 4, n - 1):
            with self.subTest(sample=k):
                state = self.js(page, """
                    const s = document.getElementById('slider');
                    s.value = String(geodesicView.data.samples.t[%d]);
                    s.dispatchEvent(new Event('input'));
                    return geodesicView.time();""" % k)
                self.assertEqual((state["k"], state["a"]), (k, 0))
                a = np.asarray(self.shot(page)).astype(int)
                magenta = (a[:, :, 0] > 200) & (a[:, :, 1] < 90) & (a[:, :, 2] > 200)
                ys, xs = np.nonzero(magenta)
                self.assertGreater(len(xs), 20, "no end-effector marker drawn")
                expected = self.js(page, "const v = geodesicView;"
                                   "return v.project(v.data.samples.ee[%d]);" % k)
                self.assertLessEqual(math.hypot(xs.mean() - expected[0], ys.mean() - expected[1]),
                                     2.0, "drawn at (%.1f, %.1f), projects to (%.1f, %.1f)" % (
                                         xs.mean(), ys.mean(), *expected))

    def test_json_round_trips_the_csv(self):
        rows = list(csv.reader(io.StringIO(self.csv)))
        header, rows = rows[0], [[float(x) for x in r] for r in rows[1:]]
        data = page_data(self.path("panda"))
        s = data["samples"]
        dof = len(data["joints"])
        self.assertEqual(dof, 7)
        self.assertEqual(header[1:1 + dof], ["q." + j["name"] for j in data["joints"]])
        self.assertEqual(len(rows), 401)
        self.assertEqual(len(s["t"]), 401)
        for k, row in enumerate(rows):
            page = ([s["t"][k]] + s["q"][k] + s["qd"][k] + s["qdd"][k] + s["ee"][k] +
                    [s["speed"][k]])
            self.assertEqual(page, row, "sample %d differs" % k)  # exact: every bit
            self.assertEqual(s["chain"][k][-1], s["ee"][k])  # the chain ends at the ee
        a = data["answer"]
        self.assertEqual((a["kind"], a["robot"], a["outcome"]), ("solve", "panda", "CONVERGED"))
        self.assertEqual(a["metric"]["kind"], "kinetic")
        self.assertEqual(a["duration"], s["t"][-1])
        self.assertGreater(len(data["baseline_ee"]), 10)

    def test_page_size(self):
        size = os.path.getsize(self.path("panda"))
        print("\n401-sample Panda page: %d bytes" % size, file=sys.stderr)
        self.assertLess(size, PAGE_LIMIT)

    def test_obstacles_drawn_each_inside_its_projected_box(self):
        page = self.open("scene")
        ids = self.js(page, "return geodesicView.obstacleIds;")
        self.assertEqual(ids, [o["id"] for o in SCENE["obstacles"]])
        self.assertEqual(page_data(self.path("scene"))["scene"]["obstacles"][0]["box"][
            "half_extents"], SCENE["obstacles"][0]["box"]["half_extents"])
        full = self.shot(page)
        for oid in ids:
            with self.subTest(obstacle=oid):
                box = self.js(page, "return geodesicView.obstacleScreenBox(%s);" % json.dumps(oid))
                self.js(page, "geodesicView.toggleObstacle(%s);" % json.dumps(oid))
                xs, ys = changed(full, self.shot(page))
                self.js(page, "geodesicView.toggleObstacle(%s);" % json.dumps(oid))
                self.assertGreater(len(xs), 150, "%s is not drawn" % oid)
                x0, y0, x1, y1 = box[0] - 2, box[1] - 2, box[2] + 2, box[3] + 2
                stray = [(x, y) for x, y in zip(xs, ys) if not (x0 <= x <= x1 and y0 <= y <= y1)]
                self.assertEqual(stray[:5], [], "%s: pixels outside its box %s" % (oid, box))
                xs, ys = changed(full, self.shot(page), threshold=0)
                self.assertEqual(len(xs), 0, "showing %s again does not restore the image" % oid)

    def test_collision_spheres_and_the_clearance_drawn(self):
        """Synthetic geometry on the Panda answer: a body at every chain point, turned by a
        rotation of its own, with one sphere whose centre (in the body frame) is the midpoint of
        the link that starts there. Drawn right, p + R·c puts it on that midpoint. And a
        clearance between two points near the arm: summarized and marked between them."""
        import numpy as np
        from google.protobuf import json_format
        from geodesic_client import view
        from geodesic_client._proto.geodesic.v1 import geodesic_pb2 as pb
        data = page_data(self.path("panda"))
        chain = np.array(data["samples"]["chain"])  # n × points × 3
        bodies = chain.shape[1] - 1
        rng = np.random.default_rng(7)
        turns = rng.normal(size=(bodies, 4))
        turns /= np.linalg.norm(turns, axis=1, keepdims=True)  # (w, x, y, z)
        geometry = pb.RobotGeometryInfo(bodies=["b%d" % i for i in range(bodies)])
        k = 200
        poses = []
        for i in range(bodies):
            w, x, y, z = turns[i]
            r = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                          [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                          [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])
            p, mid = chain[k, i], 0.5 * (chain[k, i] + chain[k, i + 1])
            c = r.T @ (mid - p)
            geometry.spheres.add(link="b%d" % i, body=i, radius=0.035,
                                 center=pb.Point3(x=c[0], y=c[1], z=c[2]))
            poses.append(list(p) + [w, x, y, z])
        data["geometry"] = json_format.MessageToDict(geometry, preserving_proto_field_name=True)
        # The same frames at every sample (only sample k is checked).
        data["samples"]["body_poses"] = [poses] * len(data["samples"]["t"])
        # A clearance (as the server will report it) between two points near the arm.
        t_min = data["samples"]["t"][k]
        a, b = chain[k, 3], chain[k, 3] + [0.05, 0.04, -0.03]
        data["clearance"] = {"min_distance": 0.0123, "t": t_min, "s": 0.5, "link": "b3",
                             "sphere": 3, "obstacle_id": "shelf", "margin": 0.02,
                             "margin_holds": False,
                             "point": dict(zip("xyz", a.tolist())),
                             "other_point": dict(zip("xyz", b.tolist()))}
        path = self.path("spheres")
        with open(path, "w", encoding="utf-8") as f:
            f.write(view.render_page(data))
        page = self.open("spheres", path)
        self.assertIn("spheres", self.js(page, "return geodesicView.layers;"))
        self.js(page, "geodesicView.setSample(%d); geodesicView.setLayerVisible('arm', false);"
                % k)
        full = self.shot(page)
        self.js(page, "geodesicView.setLayerVisible('spheres', false);")
        xs, ys = changed(full, self.shot(page))
        self.js(page, "geodesicView.setLayerVisible('spheres', true);")
        mids = 0.5 * (chain[k, :-1] + chain[k, 1:])
        circles = self.js(page, "const v = geodesicView; return %s.map((p) => "
                          "[v.project(p), v.pixelRadius(p, 0.035)]);" % json.dumps(mids.tolist()))
        self.assertGreater(len(xs), 300)
        outside = distance_to_segments(xs, ys, [(c, c, r + 3.0) for c, r in circles]) > 0
        self.assertEqual(int(outside.sum()), 0, "sphere pixels away from p + R c")
        mask = np.zeros((560, 800), bool)
        mask[ys, xs] = True
        for (x, y), r in circles:
            if r > 2:
                self.assertTrue(mask[int(round(y)), int(round(x))], "no sphere at (%g, %g)" % (x, y))
        # The minimum clearance: in the summary, and marked between its two points.
        summary = self.js(page, "return document.getElementById('summary').textContent;")
        self.assertIn("12.3 mm at t = %s s" % ("%g" % t_min), summary)
        self.assertIn("b3 sphere 3 and obstacle shelf", summary)
        self.assertIn("NOT kept", summary)
        full = self.shot(page)
        self.js(page, "geodesicView.setLayerVisible('clearance', false);")
        xs, ys = changed(full, self.shot(page))
        self.js(page, "geodesicView.setLayerVisible('clearance', true);")
        ends = self.js(page, "const v = geodesicView; return [%s, %s].map((p) => v.project(p));"
                       % (json.dumps(a.tolist()), json.dumps(b.tolist())))
        self.assertGreater(len(xs), 20, "the clearance is not marked")
        marker = self.js(page, "return geodesicView.pixelRadius(%s, 0.45 * geodesicView.armRadius);"
                         % json.dumps(a.tolist()))
        far = distance_to_segments(xs, ys, [(ends[0], ends[1], marker + 3.0)]) > 0
        # ... or in its label ("min clearance 12.3 mm"), beside the first point.
        x0, y0, x1, y1 = self.js(page, """
            const c = geodesicView.canvasRect();
            const r = document.querySelector('#labels span.clearance').getBoundingClientRect();
            return [r.left - c.x - 2, r.top - c.y - 2, r.right - c.x + 2, r.bottom - c.y + 2];""")
        far &= ~((xs >= x0) & (xs <= x1) & (ys >= y0) & (ys <= y1))
        self.assertEqual(int(far.sum()), 0, "clearance pixels away from its two points")
        self.assertEqual(page.errors(), [])

    def test_play_runs_in_the_trajectorys_time_and_loops(self):
        page = self.open("planar")  # case (a): one second
        end = self.js(page, "const t = geodesicView.data.samples.t; return t[t.length - 1];")
        self.assertEqual(end, 1.0)
        self.js(page, "geodesicView.setTime(0); document.getElementById('play').click();")
        start = time.monotonic()
        seen = []  # (wall-clock seconds since play, the view's time)
        while time.monotonic() - start < 30:
            seen.append((time.monotonic() - start, self.js(page, "return geodesicView.time().t;")))
            if len(seen) > 1 and seen[-1][1] < seen[-2][1]:
                break  # looped
            time.sleep(0.05)
        self.js(page, "document.getElementById('play').click();")
        self.assertEqual(self.js(page, "return document.getElementById('play').textContent;"),
                         "Play")
        times = [t for _, t in seen]
        self.assertTrue(any(t > 0 for t in times), "play does not move the time")
        self.assertTrue(all(0 <= t <= 1 for t in times), times)
        wrapped = [i for i in range(1, len(times)) if times[i] < times[i - 1]]
        self.assertTrue(wrapped, "no loop after %.1f s: %s" % (seen[-1][0], times[-5:]))
        # Before the loop, the view's time never runs ahead of the wall clock.
        for wall, t in seen[:wrapped[0]]:
            self.assertLessEqual(t, wall + 0.15)
        # At 0.25× it plays four times slower.
        self.js(page, "const s = document.getElementById('speed'); s.value = '0.25';"
                "s.dispatchEvent(new Event('change')); geodesicView.setTime(0);"
                "document.getElementById('play').click();")
        start = time.monotonic()
        t = 0
        while t == 0 and time.monotonic() - start < 30:
            time.sleep(0.1)
            t = self.js(page, "return geodesicView.time().t;")
        wall = time.monotonic() - start
        self.js(page, "document.getElementById('play').click();")
        self.assertGreater(t, 0)
        self.assertLessEqual(t, 0.25 * wall + 0.05)

    def mouse(self, page, kind, x, y, **extra):
        rect = page.evaluate("geodesicView.canvasRect()")
        page.send("Input.dispatchMouseEvent", dict(type=kind, x=rect["x"] + x, y=rect["y"] + y,
                                                   **extra))

    def test_orbit_zoom_and_reset(self):
        page = self.open("scene")
        probe = "const v = geodesicView; return [v.project([0.5, 0.3, 0.4]), " \
                "v.pixelRadius([0.5, 0.3, 0.4], 0.1)];"
        (p0, r0) = self.js(page, probe)
        self.mouse(page, "mousePressed", 400, 280, button="left", buttons=1, clickCount=1)
        for x in (430, 460, 490):
            self.mouse(page, "mouseMoved", x, 300, button="left", buttons=1)
        self.mouse(page, "mouseReleased", 490, 300, button="left", buttons=0, clickCount=1)
        (p1, r1) = self.js(page, probe)
        self.assertGreater(math.hypot(p1[0] - p0[0], p1[1] - p0[1]), 20, "drag does not orbit")
        self.mouse(page, "mouseWheel", 400, 280, deltaX=0, deltaY=-400)
        (_, r2) = self.js(page, probe)
        self.assertGreater(r2, 1.3 * r1, "the wheel does not zoom in")
        self.mouse(page, "mousePressed", 400, 280, button="left", buttons=1, clickCount=2)
        self.mouse(page, "mouseReleased", 400, 280, button="left", buttons=0, clickCount=2)
        (p3, r3) = self.js(page, probe)
        self.assertAlmostEqual(p3[0], p0[0], places=6)  # double-click resets the camera
        self.assertAlmostEqual(p3[1], p0[1], places=6)
        self.assertAlmostEqual(r3, r0, places=6)
        self.assertEqual(page.errors(), [])

    def test_outside_test_mode_the_canvas_fills_its_panel(self):
        page = self.open("scene-normal", self.path("scene"), fragment="")
        stage = self.js(page, "const r = document.getElementById('stage')"
                        ".getBoundingClientRect(); return [r.width, r.height];")
        canvas = self.js(page, "const r = geodesicView.canvasRect(); return [r.width, r.height];")
        self.assertAlmostEqual(canvas[0], stage[0] - 2, delta=1)  # inside a 1 px border
        self.assertAlmostEqual(canvas[1], stage[1] - 2, delta=1)
        self.assertNotEqual(canvas, [800, 560])
        self.assertEqual(page.errors(), [])

    def test_planar_arm_seen_from_above_with_x_to_the_right(self):
        page = self.open("planar")
        o, x, y = self.js(page, "const v = geodesicView;"
                          "return [v.project([0, 0, 0]), v.project([1, 0, 0]), v.project([0, 1, 0])];")
        self.assertGreater(x[0] - o[0], 50)
        self.assertLess(abs(x[1] - o[1]), 2)
        self.assertLess(y[1] - o[1], -50)
        self.assertLess(abs(y[0] - o[0]), 2)


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    CLI, SERVER = sys.argv[1], sys.argv[2]
    import cli_e2e_test
    cli_e2e_test.CLI, cli_e2e_test.SERVER = CLI, SERVER
    started = time.monotonic()
    program = unittest.main(argv=[sys.argv[0]] + sys.argv[3:], exit=False, verbosity=2)
    print("view_in_chromium_test: %.1f s" % (time.monotonic() - started))
    if not program.result.wasSuccessful():
        sys.exit(1)
    if CHROMIUM is None:
        print("SKIPPED: the browser checks need Debian's chromium (apt-get install chromium; "
              ".ci/deps.sh installs it); the CLI's error checks ran and passed")
        sys.exit(SKIP)
