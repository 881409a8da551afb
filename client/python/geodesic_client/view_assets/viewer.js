// The geodesic solver's 3-D view of one answer (a trajectory, or one configuration), its scene and
// its clearance, drawn with three.js from the JSON in the page's script element of id
// "geodesic-view-data". One viewer for every writer: the CLI (client/view_page.cc) and the
// Python package (geodesic_client/view.py) fill page.html's markers with the same files.
//
// The page's JSON, schema "geodesic.view/1" (numbers are shortest round-trip decimals, so a
// reader recovers the writer's doubles exactly; a non-finite number is null):
//   schema      "geodesic.view/1"
//   answer      kind ("shoot", "solve" or "configuration"), robot (ChainInfo.robot), metric
//               {kind: "arc-length" | "kinetic" | "combined" | "pose", c, d, rho} (the request's),
//               outcome (the outcome's name without its enum prefix, "" for a configuration),
//               length (the geodesic's length, null when unknown), duration (s, null for a
//               configuration)
//   joints      [{name, unit: "rad" | "m"}], in the order of q
//   spatial     true for a spatial arm (URDF), false for a planar one (z = 0)
//   samples     t [n] (s); q, qd, qdd [n][dof] (rad or m, per s, per s²); ee [n][3] (m); speed
//               [n] (metric speed); chain [n][points][3] (Sample.chain_points: base, joint
//               origins, end effector; m); body_poses [n][bodies][7] (Sample.body_poses as px,
//               py, pz, qw, qx, qy, qz; [] per sample when absent)
//   baseline_ee [k][3]: the joint-interpolation baseline's end-effector path (m), [] when absent
//   scene       geodesic.v1.Scene in protobuf's JSON mapping with the proto field names
//               (obstacles[].{id, sphere | box | capsule | half_space}, margin, ...), or null
//   geometry    geodesic.v1.RobotGeometryInfo (bodies, spheres[].{link, body, center, radius}),
//               or null; its spheres are drawn at the samples' body_poses
//   clearance   geodesic.v1.Clearance (min_distance, t, link, sphere, obstacle_id, point,
//               other_point, margin, margin_holds, ...), or null
// Fields the proto JSON leaves out take their proto defaults (0, "", identity orientation).
//
// Test hook (window.geodesicView, ready once drawn): setTime(t), setSample(k), time(),
// project([x, y, z]) -> [px, py] in canvas pixels, pixelRadius([x, y, z], r), canvasRect(),
// setLayerVisible(name, visible), layers, obstacleIds, setObstacleVisible(id, visible),
// toggleObstacle(id), obstacleScreenBox(id) -> [x0, y0, x1, y1], armRadius, eeColor, data.
// With #test in the URL the canvas is 800 × 560 CSS pixels at device pixel ratio 1. The page
// draws only when something changes (no animation loop unless playing).

const TEST = location.hash === '#test';
const TEST_SIZE = [800, 560];
const JOINT_COLORS = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd', '#8c564b',
  '#e377c2', '#7f7f7f', '#bcbd22', '#17becf'];
const EE_COLOR = 0xff00ff;  // the end-effector marker; nothing else is drawn in this colour
const KIND_TITLES = { shoot: 'Initial-value geodesic', solve: 'Two-point geodesic',
  configuration: 'Configuration' };

const data = JSON.parse(document.getElementById('geodesic-view-data').textContent);
let THREE = null;  // the module, loaded at the end of this file

async function loadThree() {
  const source = document.getElementById('geodesic-view-three').textContent;
  const url = URL.createObjectURL(new Blob([source], { type: 'text/javascript' }));
  try {
    return await import(url);
  } finally {
    URL.revokeObjectURL(url);
  }
}

function fail(e) {
  const box = document.getElementById('error');
  box.style.display = 'block';
  box.textContent = 'The view cannot be drawn: ' + (e && e.message ? e.message : e);
  console.error('geodesic view:', e);
}

// ---------------------------------------------------------------------------------------------
// Reading the data
// ---------------------------------------------------------------------------------------------

// JSON numbers, nulls (non-finite) and proto JSON's "Infinity"/"NaN" strings.
function num(v) {
  if (typeof v === 'number') return v;
  if (v === null || v === undefined) return NaN;
  return Number(v);
}
const numOr = (v, fallback) => (v === undefined ? fallback : num(v));
const vec = (a) => new THREE.Vector3(num(a[0]), num(a[1]), num(a[2]));
const point = (p) => new THREE.Vector3(numOr(p?.x, 0), numOr(p?.y, 0), numOr(p?.z, 0));

// A proto Quaternion (unset: the identity; a zero one too).
function quaternion(o) {
  if (!o) return new THREE.Quaternion();
  const q = new THREE.Quaternion(numOr(o.x, 0), numOr(o.y, 0), numOr(o.z, 0), numOr(o.w, 0));
  return q.length() > 1e-12 ? q.normalize() : new THREE.Quaternion();
}

function readSamples(s) {
  const n = s.t.length;
  const rows = (m) => (m || []).map((r) => r.map(num));
  const chain = (s.chain || []).map((pts) => pts.map(vec));
  const poses = (s.body_poses || []).map((body) => body.map((p) => ({
    position: vec(p),
    orientation: quaternion({ w: p[3], x: p[4], y: p[5], z: p[6] }),
  })));
  return {
    n,
    t: s.t.map(num),
    q: rows(s.q),
    qd: rows(s.qd),
    ee: (s.ee || []).map(vec),
    chain,
    poses,
    hasChain: chain.length === n && n > 0 && chain.every((c) => c.length >= 2),
    hasPoses: poses.length === n && n > 0 && poses.every((p) => p.length > 0),
  };
}

// ---------------------------------------------------------------------------------------------
// Formatting
// ---------------------------------------------------------------------------------------------

function fmt(v, digits = 6) {
  if (v === null || v === undefined || Number.isNaN(v)) return 'n/a';
  if (!Number.isFinite(v)) return v > 0 ? '∞' : '−∞';
  if (v === 0) return '0';
  const s = Number(v).toPrecision(digits);
  return s.includes('e') ? s.replace(/\.?0+e/, 'e') : s.replace(/(\.\d*?)0+$/, '$1').replace(/\.$/, '');
}

function metricLabel(m) {
  if (!m) return '';
  switch (m.kind) {
    case 'arc-length': return 'arc-length metric';
    case 'kinetic': return 'kinetic-energy metric';
    case 'combined': return `combined metric c = ${fmt(num(m.c))}, d = ${fmt(num(m.d))}`;
    case 'pose': return `pose metric rho = ${fmt(num(m.rho))} m/rad`;
    default: return String(m.kind || '');
  }
}

// 1, 2 or 5 times a power of ten, near x.
function niceStep(x) {
  const p = Math.pow(10, Math.floor(Math.log10(x)));
  const f = x / p;
  return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * p;
}

function tickLabel(v, step) {
  const decimals = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
  return v.toFixed(decimals);
}

// ---------------------------------------------------------------------------------------------
// The 3-D scene
// ---------------------------------------------------------------------------------------------

const Y_AXIS = () => new THREE.Vector3(0, 1, 0);

// Places a mesh whose geometry runs along +y over unit length between a and b.
function placeAlong(mesh, a, b, radius) {
  const d = new THREE.Vector3().subVectors(b, a);
  const length = d.length();
  mesh.visible = length > 1e-9;
  if (!mesh.visible) return;
  mesh.position.addVectors(a, b).multiplyScalar(0.5);
  mesh.quaternion.setFromUnitVectors(Y_AXIS(), d.divideScalar(length));
  mesh.scale.set(radius, length, radius);
}

// The arm as capsules from its chain points: a cylinder per link, a ball at every point.
class ArmFigure {
  constructor(points, radius) {
    this.radius = radius;
    this.group = new THREE.Group();
    const linkMaterial = new THREE.MeshLambertMaterial({ color: 0x3d6fb6 });
    const jointMaterial = new THREE.MeshLambertMaterial({ color: 0x24426e });
    const cylinder = new THREE.CylinderGeometry(1, 1, 1, 24, 1, true);
    const ball = new THREE.SphereGeometry(radius, 24, 16);
    this.links = [];
    this.joints = [];
    for (let i = 0; i + 1 < points; ++i) {
      this.links.push(new THREE.Mesh(cylinder, linkMaterial));
    }
    for (let i = 0; i < points; ++i) this.joints.push(new THREE.Mesh(ball, jointMaterial));
    for (const m of [...this.links, ...this.joints]) this.group.add(m);
  }

  set(points) {
    this.links.forEach((m, i) => placeAlong(m, points[i], points[i + 1], this.radius));
    this.joints.forEach((m, i) => m.position.copy(points[i]));
  }
}

// The robot's collision spheres, placed by the body poses.
class SphereFigure {
  constructor(geometry) {
    this.spheres = (geometry.spheres || []).map((s) => ({
      body: numOr(s.body, 0), center: point(s.center), radius: numOr(s.radius, 0),
    }));
    this.group = new THREE.Group();
    const material = new THREE.MeshLambertMaterial({ color: 0xf28e2b, transparent: true,
      opacity: 0.5, depthWrite: false });
    const unit = new THREE.SphereGeometry(1, 24, 16);
    this.meshes = this.spheres.map((s) => {
      const m = new THREE.Mesh(unit, material);
      m.scale.setScalar(s.radius);
      this.group.add(m);
      return m;
    });
  }

  // poses: [{position, orientation}] per body.
  set(poses) {
    this.spheres.forEach((s, i) => {
      const pose = poses[s.body];
      const m = this.meshes[i];
      m.visible = pose !== undefined;
      if (m.visible) {
        m.position.copy(s.center).applyQuaternion(pose.orientation).add(pose.position);
      }
    });
  }

  // Every sphere's centre over all samples, for the bounds.
  centres(allPoses) {
    const out = [];
    for (const poses of allPoses) {
      this.spheres.forEach((s) => {
        const pose = poses[s.body];
        if (pose) out.push([s.center.clone().applyQuaternion(pose.orientation).add(pose.position),
          s.radius]);
      });
    }
    return out;
  }
}

const OBSTACLE_KINDS = ['sphere', 'box', 'capsule', 'half_space'];

function obstacleKind(o) {
  return OBSTACLE_KINDS.find((k) => o[k] !== undefined) || 'none';
}

// The points (with radii) a bounded obstacle occupies, for the bounds; half-spaces none.
function obstacleExtent(o) {
  const kind = obstacleKind(o);
  if (kind === 'sphere') return [[point(o.sphere.center), numOr(o.sphere.radius, 0)]];
  if (kind === 'capsule') {
    const r = numOr(o.capsule.radius, 0);
    return [[point(o.capsule.a), r], [point(o.capsule.b), r]];
  }
  if (kind === 'box') {
    const h = (o.box.half_extents || []).map(num);
    const r = Math.hypot(h[0] || 0, h[1] || 0, h[2] || 0);
    return [[point(o.box.center), r]];
  }
  return [];
}

function obstacleObject(o, bounds) {
  const kind = obstacleKind(o);
  const group = new THREE.Group();
  group.name = o.id || '';
  const material = new THREE.MeshLambertMaterial({ color: 0x8fa3bf, transparent: true,
    opacity: kind === 'half_space' ? 0.3 : 0.6, side: THREE.DoubleSide, depthWrite: false });
  let mesh = null;
  if (kind === 'sphere') {
    mesh = new THREE.Mesh(new THREE.SphereGeometry(numOr(o.sphere.radius, 0), 40, 24), material);
    mesh.position.copy(point(o.sphere.center));
  } else if (kind === 'box') {
    const h = (o.box.half_extents || []).map(num);
    const geometry = new THREE.BoxGeometry(2 * h[0], 2 * h[1], 2 * h[2]);
    mesh = new THREE.Mesh(geometry, material);
    mesh.add(new THREE.LineSegments(new THREE.EdgesGeometry(geometry),
      new THREE.LineBasicMaterial({ color: 0x4f5f7a })));
    mesh.position.copy(point(o.box.center));
    mesh.quaternion.copy(quaternion(o.box.orientation));
  } else if (kind === 'capsule') {
    const a = point(o.capsule.a);
    const b = point(o.capsule.b);
    const r = numOr(o.capsule.radius, 0);
    const length = a.distanceTo(b);
    mesh = new THREE.Mesh(length > 1e-9 ? new THREE.CapsuleGeometry(r, length, 12, 32)
      : new THREE.SphereGeometry(r, 40, 24), material);
    mesh.position.addVectors(a, b).multiplyScalar(0.5);
    if (length > 1e-9) {
      mesh.quaternion.setFromUnitVectors(Y_AXIS(), b.clone().sub(a).divideScalar(length));
    }
  } else if (kind === 'half_space') {
    // The plane drawn as a square around the rest of the scene, the solid side below it.
    const n = point(o.half_space.normal).normalize();
    const p = point(o.half_space.point);
    const sphere = bounds.getBoundingSphere(new THREE.Sphere());
    const side = 2.4 * Math.max(sphere.radius, 0.25);
    mesh = new THREE.Mesh(new THREE.PlaneGeometry(side, side), material);
    const c = sphere.center.clone();
    mesh.position.copy(c.sub(n.clone().multiplyScalar(n.dot(c.clone().sub(p)))));
    mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, 0, 1), n);
  }
  if (mesh) group.add(mesh);
  return group;
}

function boundsOf(samples, baseline, scene, spheres) {
  const box = new THREE.Box3();
  const addBall = (c, r) => {
    if (![c.x, c.y, c.z, r].every(Number.isFinite)) return;
    box.expandByPoint(c.clone().addScalar(r));
    box.expandByPoint(c.clone().subScalar(r));
  };
  for (const pts of samples.chain) for (const p of pts) addBall(p, 0);
  for (const p of samples.ee) addBall(p, 0);
  for (const p of baseline) addBall(p, 0);
  if (spheres) for (const [c, r] of spheres.centres(samples.poses)) addBall(c, r);
  for (const o of scene?.obstacles || []) for (const [c, r] of obstacleExtent(o)) addBall(c, r);
  if (box.isEmpty()) box.set(new THREE.Vector3(-0.5, -0.5, -0.5), new THREE.Vector3(0.5, 0.5, 0.5));
  const size = box.getSize(new THREE.Vector3());
  const minimum = 0.05 * Math.max(size.x, size.y, size.z, 0.2);
  box.expandByVector(new THREE.Vector3(minimum, minimum, minimum).multiplyScalar(0.5));
  return box;
}

// Axes through the origin in metres with ticks and labels, and a grid in the x-y plane (planar
// arms: no z axis, which would point at the camera).
function buildAxes(bounds, labels, spatial) {
  const group = new THREE.Group();
  const extent = Math.max(...bounds.min.toArray().map(Math.abs), ...bounds.max.toArray().map(Math.abs));
  const step = niceStep(extent / 4);
  const length = Math.ceil(extent / step - 1e-9) * step;
  const tick = length / 60;
  const axes = [[new THREE.Vector3(1, 0, 0), 0xd62728, 'x', new THREE.Vector3(0, 1, 0)],
    [new THREE.Vector3(0, 1, 0), 0x2ca02c, 'y', new THREE.Vector3(1, 0, 0)],
    [new THREE.Vector3(0, 0, 1), 0x1f77b4, 'z', new THREE.Vector3(1, 0, 0)]];
  for (const [dir, color, name, across] of spatial ? axes : axes.slice(0, 2)) {
    const pts = [new THREE.Vector3(), dir.clone().multiplyScalar(length)];
    const ticks = Math.round(length / step);
    for (let i = 1; i <= ticks; ++i) {
      const at = dir.clone().multiplyScalar(i * step);
      pts.push(at.clone().addScaledVector(across, -tick), at.clone().addScaledVector(across, tick));
      const text = tickLabel(i * step, step) + (i === ticks ? ' m' : '');
      labels.push({ text, at: at.clone().addScaledVector(across, -4 * tick) });
    }
    const geometry = new THREE.BufferGeometry().setFromPoints(pts);
    const line = new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ color }));
    line.renderOrder = 1;  // after the grid, which lies in the same plane
    group.add(line);
    labels.push({ text: name, at: dir.clone().multiplyScalar(length * 1.06), cls: 'axis' });
  }
  const grid = new THREE.GridHelper(2 * length, Math.round(2 * length / step), 0xc3c8d2, 0xe4e7ec);
  grid.rotation.x = Math.PI / 2;  // from the x-z plane into the x-y plane
  grid.material.depthWrite = false;  // never hides the axes or the arm lying on it
  grid.renderOrder = -1;
  group.add(grid);
  return group;
}

// ---------------------------------------------------------------------------------------------
// Camera: orbit about a target, zoom, pan
// ---------------------------------------------------------------------------------------------

class Orbit {
  constructor(camera, bounds, spatial) {
    this.camera = camera;
    this.bounds = bounds;
    this.spatial = spatial;
    this.reset();
  }

  reset() {
    const sphere = this.bounds.getBoundingSphere(new THREE.Sphere());
    this.target = sphere.center.clone();
    const vertical = THREE.MathUtils.degToRad(this.camera.fov);
    const horizontal = 2 * Math.atan(Math.tan(vertical / 2) * this.camera.aspect);
    this.distance = 1.08 * sphere.radius / Math.sin(Math.min(vertical, horizontal) / 2);
    // Spatial arms from the front right and above; planar arms from above, x to the right.
    this.azimuth = this.spatial ? THREE.MathUtils.degToRad(-55) : -Math.PI / 2;
    this.elevation = this.spatial ? THREE.MathUtils.degToRad(24) : Math.PI / 2 - 1e-4;
    this.apply();
  }

  apply() {
    const c = this.camera;
    const e = this.elevation;
    const a = this.azimuth;
    c.up.set(0, 0, 1);
    c.position.set(Math.cos(e) * Math.cos(a), Math.cos(e) * Math.sin(a), Math.sin(e))
      .multiplyScalar(this.distance).add(this.target);
    c.near = this.distance / 200;
    c.far = this.distance * 50;
    c.lookAt(this.target);
    c.updateProjectionMatrix();
    c.updateMatrixWorld();
  }

  rotate(dx, dy) {
    this.azimuth -= dx * 0.008;
    this.elevation = THREE.MathUtils.clamp(this.elevation + dy * 0.008, -Math.PI / 2 + 1e-4,
      Math.PI / 2 - 1e-4);
    this.apply();
  }

  pan(dx, dy, heightPx) {
    const scale = 2 * this.distance * Math.tan(THREE.MathUtils.degToRad(this.camera.fov) / 2) /
      heightPx;
    const right = new THREE.Vector3().setFromMatrixColumn(this.camera.matrixWorld, 0);
    const up = new THREE.Vector3().setFromMatrixColumn(this.camera.matrixWorld, 1);
    this.target.addScaledVector(right, -dx * scale).addScaledVector(up, dy * scale);
    this.apply();
  }

  zoom(factor) {
    this.distance = THREE.MathUtils.clamp(this.distance * factor, 1e-3, 1e4);
    this.apply();
  }
}

function attachPointer(canvas, orbit, redraw) {
  let drag = null;
  canvas.addEventListener('contextmenu', (e) => e.preventDefault());
  canvas.addEventListener('pointerdown', (e) => {
    drag = { x: e.clientX, y: e.clientY, pan: e.button === 2 || e.shiftKey };
    canvas.setPointerCapture(e.pointerId);
  });
  canvas.addEventListener('pointermove', (e) => {
    if (!drag) return;
    const dx = e.clientX - drag.x;
    const dy = e.clientY - drag.y;
    drag.x = e.clientX;
    drag.y = e.clientY;
    if (drag.pan) orbit.pan(dx, dy, canvas.clientHeight);
    else orbit.rotate(dx, dy);
    redraw();
  });
  const end = () => { drag = null; };
  canvas.addEventListener('pointerup', end);
  canvas.addEventListener('pointercancel', end);
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    orbit.zoom(Math.exp(e.deltaY * 0.0015));
    redraw();
  }, { passive: false });
  canvas.addEventListener('dblclick', () => { orbit.reset(); redraw(); });
}

// ---------------------------------------------------------------------------------------------
// Joint angles and rates against time (2-D canvas), with a cursor
// ---------------------------------------------------------------------------------------------

class JointPlot {
  constructor(base, cursor, t, series, unit, marks) {
    this.base = base;
    this.cursor = cursor;
    this.t = t;
    this.series = series;  // [n][dof]
    this.unit = unit;
    this.marks = marks;    // times marked with a dashed red line (the minimum clearance)
    this.margin = { left: 46, right: 8, top: 8, bottom: 18 };
  }

  layout() {
    const ratio = TEST ? 1 : window.devicePixelRatio || 1;
    const width = this.base.clientWidth;
    const height = this.base.clientHeight;
    for (const c of [this.base, this.cursor]) {
      c.width = Math.round(width * ratio);
      c.height = Math.round(height * ratio);
      c.style.width = width + 'px';
      c.style.height = height + 'px';
    }
    this.ratio = ratio;
    this.width = width;
    this.height = height;
    const values = this.series.flat().filter(Number.isFinite);
    let lo = Math.min(...values);
    let hi = Math.max(...values);
    if (!(hi > lo)) { lo -= 1; hi += 1; }
    const pad = 0.06 * (hi - lo);
    this.lo = lo - pad;
    this.hi = hi + pad;
    this.t0 = this.t[0];
    this.t1 = this.t[this.t.length - 1] > this.t0 ? this.t[this.t.length - 1] : this.t0 + 1;
    this.draw();
  }

  x(t) {
    const m = this.margin;
    return m.left + (t - this.t0) / (this.t1 - this.t0) * (this.width - m.left - m.right);
  }

  y(v) {
    const m = this.margin;
    return m.top + (this.hi - v) / (this.hi - this.lo) * (this.height - m.top - m.bottom);
  }

  draw() {
    const g = this.base.getContext('2d');
    g.setTransform(this.ratio, 0, 0, this.ratio, 0, 0);
    g.clearRect(0, 0, this.width, this.height);
    g.font = '10px "DejaVu Sans", sans-serif';
    g.fillStyle = '#5b6475';
    g.strokeStyle = '#e4e7ec';
    g.lineWidth = 1;
    const yStep = niceStep((this.hi - this.lo) / 4);
    g.textAlign = 'right';
    g.textBaseline = 'middle';
    for (let v = Math.ceil(this.lo / yStep) * yStep; v <= this.hi; v += yStep) {
      g.beginPath();
      g.moveTo(this.margin.left, this.y(v));
      g.lineTo(this.width - this.margin.right, this.y(v));
      g.stroke();
      g.fillText(tickLabel(v, yStep), this.margin.left - 4, this.y(v));
    }
    const tStep = niceStep((this.t1 - this.t0) / 5);
    g.textAlign = 'center';
    g.textBaseline = 'top';
    for (let t = Math.ceil(this.t0 / tStep) * tStep; t <= this.t1 + 1e-12; t += tStep) {
      g.fillText(tickLabel(t, tStep), this.x(t), this.height - this.margin.bottom + 3);
    }
    g.save();
    g.strokeStyle = '#c0182b';
    g.setLineDash([4, 3]);
    for (const t of this.marks) {
      g.beginPath();
      g.moveTo(this.x(t), this.margin.top);
      g.lineTo(this.x(t), this.height - this.margin.bottom);
      g.stroke();
    }
    g.restore();
    const dof = this.series[0] ? this.series[0].length : 0;
    g.lineWidth = 1.5;
    for (let j = 0; j < dof; ++j) {
      g.strokeStyle = JOINT_COLORS[j % JOINT_COLORS.length];
      g.beginPath();
      this.series.forEach((row, k) => {
        if (k === 0) g.moveTo(this.x(this.t[k]), this.y(row[j]));
        else g.lineTo(this.x(this.t[k]), this.y(row[j]));
      });
      g.stroke();
    }
  }

  setCursor(t, values) {
    const g = this.cursor.getContext('2d');
    g.setTransform(this.ratio, 0, 0, this.ratio, 0, 0);
    g.clearRect(0, 0, this.width, this.height);
    g.strokeStyle = '#1d2330';
    g.lineWidth = 1;
    g.beginPath();
    g.moveTo(this.x(t), this.margin.top);
    g.lineTo(this.x(t), this.height - this.margin.bottom);
    g.stroke();
    values.forEach((v, j) => {
      g.fillStyle = JOINT_COLORS[j % JOINT_COLORS.length];
      g.beginPath();
      g.arc(this.x(t), this.y(v), 3, 0, 2 * Math.PI);
      g.fill();
    });
  }
}

// ---------------------------------------------------------------------------------------------
// The page
// ---------------------------------------------------------------------------------------------

function lerpRow(rows, k, a) {
  const r0 = rows[k];
  const r1 = rows[Math.min(k + 1, rows.length - 1)];
  return r0.map((v, j) => v + a * (r1[j] - v));
}

function lerpPoints(points, k, a) {
  const p0 = points[k];
  const p1 = points[Math.min(k + 1, points.length - 1)];
  return p0.map((p, i) => p.clone().lerp(p1[i], a));
}

function lerpPoses(poses, k, a) {
  const p0 = poses[k];
  const p1 = poses[Math.min(k + 1, poses.length - 1)];
  return p0.map((p, i) => ({
    position: p.position.clone().lerp(p1[i].position, a),
    orientation: p.orientation.clone().slerp(p1[i].orientation, a),
  }));
}

function element(tag, attributes = {}, text = '') {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attributes)) e.setAttribute(k, v);
  if (text) e.textContent = text;
  return e;
}

class Viewer {
  constructor() {
    this.samples = readSamples(data.samples);
    this.baseline = (data.baseline_ee || []).map(vec);
    this.scene = data.scene || null;
    this.clearance = data.clearance || null;
    this.stage = document.getElementById('stage');
    this.labels = [];
    this.layers = {};
    this.obstacles = new Map();
    this.playing = false;
    this.speed = 1;  // playing speed: 1 plays in the trajectory's own time
    this.state = { t: 0, k: 0, a: 0 };

    const s = this.samples;
    this.spheres = data.geometry && s.hasPoses ? new SphereFigure(data.geometry) : null;
    this.bounds = boundsOf(s, this.baseline, this.scene, this.spheres);
    this.buildRenderer();
    this.buildWorld();
    this.buildPanel();
    this.buildPlots();
    this.bindControls();
    this.setSample(0);
  }

  buildRenderer() {
    if (TEST) this.stage.classList.add('fixed');
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(TEST ? 1 : window.devicePixelRatio || 1);
    this.stage.insertBefore(this.renderer.domElement, this.stage.firstChild);
    this.camera = new THREE.PerspectiveCamera(35, 1, 0.01, 100);
    this.resize();
    this.orbit = new Orbit(this.camera, this.bounds, data.spatial !== false);
    attachPointer(this.renderer.domElement, this.orbit, () => this.render());
    if (!TEST && window.ResizeObserver) {
      new ResizeObserver(() => { this.resize(); this.orbit.apply(); this.render(); })
        .observe(this.stage);
    }
  }

  resize() {
    const [w, h] = TEST ? TEST_SIZE : [this.stage.clientWidth, this.stage.clientHeight];
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }

  addLayer(name, label, object) {
    this.layers[name] = { label, object };
    this.world.add(object);
    return object;
  }

  buildWorld() {
    const s = this.samples;
    const world = new THREE.Scene();
    this.world = world;
    world.background = new THREE.Color(0xffffff);
    world.add(new THREE.HemisphereLight(0xffffff, 0x7d8796, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(1.5, -2.5, 4);
    world.add(sun);

    const axisLabels = [];
    this.addLayer('axes', 'axes and grid (m)',
      buildAxes(this.bounds, axisLabels, data.spatial !== false));
    for (const l of axisLabels) this.addLabel(l.text, l.at, 'axes', l.cls);

    const reach = s.hasChain ? s.chain[0].reduce((sum, p, i, pts) =>
      (i ? sum + p.distanceTo(pts[i - 1]) : 0), 0) : 0;
    const size = this.bounds.getSize(new THREE.Vector3()).length();
    this.armRadius = Math.max(0.025 * (reach > 0 ? reach : size), 1e-3) * (this.spheres ? 0.5 : 1);
    if (s.hasChain) {
      this.arm = new ArmFigure(s.chain[0].length, this.armRadius);
      this.addLayer('arm', 'arm (links as capsules)', this.arm.group);
    }
    if (this.spheres) this.addLayer('spheres', 'collision spheres', this.spheres.group);
    if (s.ee.length === s.n && s.n > 1) {
      this.addLayer('trace', 'end-effector trace', new THREE.Line(
        new THREE.BufferGeometry().setFromPoints(s.ee),
        new THREE.LineBasicMaterial({ color: 0xd95f02 })));
    }
    if (this.baseline.length > 1) {
      const line = new THREE.Line(new THREE.BufferGeometry().setFromPoints(this.baseline),
        new THREE.LineDashedMaterial({ color: 0x555555, dashSize: size / 80, gapSize: size / 120 }));
      line.computeLineDistances();
      this.addLayer('baseline', 'joint-interpolation baseline (end effector)', line);
    }
    if (s.ee.length === s.n) {
      this.eeMarker = new THREE.Mesh(new THREE.SphereGeometry(this.armRadius * 1.3, 24, 16),
        new THREE.MeshBasicMaterial({ color: EE_COLOR, depthTest: false, transparent: true }));
      this.eeMarker.renderOrder = 1000;  // on top of everything, in its own colour
      this.addLayer('ee', 'end effector', this.eeMarker);
    }
    this.buildObstacles();
    this.buildClearance();
  }

  buildObstacles() {
    const list = this.scene?.obstacles || [];
    if (list.length === 0) return;
    const group = new THREE.Group();
    const bounded = this.bounds.clone();
    for (const o of list) {
      const object = obstacleObject(o, bounded);
      this.obstacles.set(o.id || '', object);
      group.add(object);
    }
    this.addLayer('obstacles', 'obstacles', group);
  }

  buildClearance() {
    const c = this.clearance;
    if (!c || !Number.isFinite(num(c.min_distance ?? 0))) return;
    const group = new THREE.Group();
    const a = point(c.point);
    const b = point(c.other_point);
    const material = new THREE.MeshBasicMaterial({ color: 0xc0182b });
    for (const p of [a, b]) {
      const m = new THREE.Mesh(new THREE.SphereGeometry(this.armRadius * 0.45, 16, 12), material);
      m.position.copy(p);
      group.add(m);
    }
    group.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints([a, b]),
      new THREE.LineBasicMaterial({ color: 0xc0182b })));
    this.addLayer('clearance', 'minimum clearance', group);
    this.addLabel(`min clearance ${fmt(num(c.min_distance ?? 0) * 1000, 4)} mm`, a, 'clearance',
      'clearance');
  }

  addLabel(text, at, layer, cls) {
    const span = element('span', cls ? { class: cls } : {}, text);
    document.getElementById('labels').appendChild(span);
    this.labels.push({ span, at, layer });
  }

  // -------------------------------------------------------------------------------------------

  summaryRows() {
    const a = data.answer || {};
    const s = this.samples;
    const rows = [['robot', a.robot || ''], ['metric', metricLabel(a.metric)]];
    if (a.outcome) rows.push(['outcome', a.outcome]);
    if (a.length !== undefined && a.kind !== 'configuration') rows.push(['length', fmt(num(a.length), 10)]);
    if (a.kind !== 'configuration') {
      rows.push(['duration', fmt(num(a.duration), 10) + ' s']);
      rows.push(['samples', String(s.n)]);
    } else if (s.n > 0) {
      rows.push(['q', '(' + s.q[0].map((v) => fmt(v, 6)).join(', ') + ')']);
    }
    if (s.ee.length > 0) {
      const e = s.ee[s.n - 1];
      rows.push([a.kind === 'configuration' ? 'end effector' : 'end effector at the end',
        `(${fmt(e.x)}, ${fmt(e.y)}, ${fmt(e.z)}) m`]);
    }
    if (this.scene) {
      const n = (this.scene.obstacles || []).length;
      rows.push(['scene', `${n} obstacle${n === 1 ? '' : 's'}, margin ${fmt(numOr(this.scene.margin, 0))} m`]);
    }
    const g = data.geometry;
    if (g) {
      const spheres = (g.spheres || []).length;
      rows.push(['collision model', `${spheres} sphere${spheres === 1 ? '' : 's'} on ` +
        `${(g.bodies || []).length} bodies` + (g.self_collision ? ', self-collision checked' : '') +
        (this.spheres ? '' : ' (not drawn: the samples carry no body poses)')]);
    }
    const c = this.clearance;
    if (c) {
      const d = num(c.min_distance ?? 0);
      if (!Number.isFinite(d)) {
        rows.push(['min clearance', 'nothing checked']);
      } else {
        rows.push(['min clearance', `${fmt(d * 1000, 6)} mm at t = ${fmt(numOr(c.t, 0))} s ` +
          `(s = ${fmt(numOr(c.s, 0), 4)})`, numOr(c.t, 0)]);
        const other = c.obstacle_id ? `obstacle ${c.obstacle_id}`
          : `${c.other_link || ''} sphere ${numOr(c.other_sphere, 0)} (self)`;
        rows.push(['between', `${c.link || ''} sphere ${numOr(c.sphere, 0)} and ${other}`]);
      }
      rows.push(['margin', `${fmt(numOr(c.margin, 0))} m, ` +
        (c.margin_holds ? 'kept along the whole path' : 'NOT kept along the whole path')]);
    }
    return rows;
  }

  buildPanel() {
    const a = data.answer || {};
    const title = `${KIND_TITLES[a.kind] || 'Answer'}: ${a.robot || ''}` +
      (a.metric ? ', ' + metricLabel(a.metric) : '');
    document.getElementById('title').textContent = title;
    document.title = 'geodesic view: ' + title;
    const table = document.getElementById('summary');
    for (const [key, value, jump] of this.summaryRows()) {
      const tr = element('tr');
      tr.appendChild(element('th', {}, key));
      const td = element('td', {}, value);
      if (jump !== undefined) {
        const go = element('button', { class: 'link', type: 'button' }, 'show');
        go.addEventListener('click', () => this.setTime(jump));
        td.append(' ', go);
      }
      tr.appendChild(td);
      table.appendChild(tr);
    }
    const layers = document.getElementById('layers');
    this.layerBoxes = {};
    for (const [name, layer] of Object.entries(this.layers)) {
      const box = element('input', { type: 'checkbox', 'data-layer': name });
      box.checked = true;
      box.addEventListener('change', () => this.setLayerVisible(name, box.checked));
      const label = element('label');
      label.append(box, ' ' + layer.label);
      layers.appendChild(label);
      this.layerBoxes[name] = box;
    }
    const list = document.getElementById('obstacles');
    this.obstacleBoxes = new Map();
    document.getElementById('obstacles-box').style.display = this.obstacles.size ? '' : 'none';
    for (const o of this.scene?.obstacles || []) {
      const box = element('input', { type: 'checkbox', 'data-obstacle': o.id || '' });
      box.checked = true;
      box.addEventListener('change', () => this.setObstacleVisible(o.id || '', box.checked));
      const label = element('label');
      label.append(box, ` ${o.id || '(no id)'} (${obstacleKind(o).replace('_', '-')})`);
      list.appendChild(label);
      this.obstacleBoxes.set(o.id || '', box);
    }
  }

  buildPlots() {
    const s = this.samples;
    const joints = data.joints || [];
    const units = new Set(joints.map((j) => j.unit || 'rad'));
    const unit = units.size === 1 ? [...units][0] : 'rad or m';
    document.getElementById('q-caption').textContent = `joint positions (${unit}) against time (s)`;
    document.getElementById('qd-caption').textContent = `joint rates (${unit}/s) against time (s)`;
    if (s.n < 2) {
      document.getElementById('plots').style.display = 'none';
      document.getElementById('controls').style.display = 'none';
      this.plots = [];
      return;
    }
    const marks = this.clearance && Number.isFinite(num(this.clearance.min_distance ?? 0))
      ? [numOr(this.clearance.t, 0)] : [];
    this.plots = [
      new JointPlot(document.getElementById('q-plot'), document.getElementById('q-cursor'), s.t,
        s.q, unit, marks),
      new JointPlot(document.getElementById('qd-plot'), document.getElementById('qd-cursor'), s.t,
        s.qd, unit + '/s', marks),
    ];
    for (const p of this.plots) p.layout();
    if (!TEST && window.ResizeObserver) {
      new ResizeObserver(() => {
        for (const p of this.plots) p.layout();
        this.updateCursors();
      }).observe(document.getElementById('plots'));
    }
    const legend = document.getElementById('legend');
    const dof = s.q[0] ? s.q[0].length : 0;
    for (let j = 0; j < dof; ++j) {
      const item = element('span');
      const swatch = element('i');
      swatch.style.background = JOINT_COLORS[j % JOINT_COLORS.length];
      item.append(swatch, joints[j]?.name || 'q' + j);
      legend.appendChild(item);
    }
  }

  bindControls() {
    const s = this.samples;
    const slider = document.getElementById('slider');
    this.slider = slider;
    slider.min = String(s.t[0] ?? 0);
    slider.max = String(s.t[s.n - 1] ?? 0);
    slider.addEventListener('input', () => this.setTime(Number(slider.value)));
    const speed = document.getElementById('speed');
    speed.addEventListener('change', () => { this.speed = Number(speed.value); });
    this.playButton = document.getElementById('play');
    this.playButton.addEventListener('click', () => this.setPlaying(!this.playing));
    document.addEventListener('keydown', (e) => {
      const t = e.target;
      if (t instanceof HTMLSelectElement || (t instanceof HTMLInputElement && t.type !== 'range')) {
        return;  // the control's own keys
      }
      if (e.key === ' ') {
        e.preventDefault();
        this.setPlaying(!this.playing);
      } else if (e.key === 'ArrowRight' || e.key === 'ArrowLeft') {
        e.preventDefault();
        const k = this.state.k + (this.state.a > 0 && e.key === 'ArrowRight' ? 1 : 0);
        this.setSample(Math.max(0, Math.min(s.n - 1, k + (e.key === 'ArrowRight' ? 1 : -1))));
      }
    });
  }

  // -------------------------------------------------------------------------------------------

  setPlaying(on) {
    const s = this.samples;
    this.playing = on && s.n > 1 && s.t[s.n - 1] > s.t[0];
    this.playButton.textContent = this.playing ? 'Pause' : 'Play';
    if (!this.playing) return;
    let last = null;
    const step = (now) => {
      if (!this.playing) return;
      if (last !== null) {
        // One loop takes the trajectory's own duration.
        const t0 = s.t[0];
        const span = s.t[s.n - 1] - t0;
        const t = this.state.t + (now - last) / 1000 * this.speed;
        this.setTime(t > t0 + span ? t0 + ((t - t0) % span) : t);
      }
      last = now;
      requestAnimationFrame(step);
    };
    requestAnimationFrame(step);
  }

  setTime(t) {
    const s = this.samples;
    if (s.n === 0) return;
    const times = s.t;
    const tc = Math.min(Math.max(t, times[0]), times[s.n - 1]);
    let lo = 0;
    let hi = s.n - 1;
    while (lo < hi) {  // the last sample at or before tc
      const mid = (lo + hi + 1) >> 1;
      if (times[mid] <= tc) lo = mid;
      else hi = mid - 1;
    }
    const k = lo;
    const a = k + 1 < s.n ? (tc - times[k]) / (times[k + 1] - times[k]) : 0;
    this.show(tc, k, a);
  }

  setSample(k) {
    const s = this.samples;
    if (s.n === 0) return;
    const i = Math.max(0, Math.min(s.n - 1, Math.round(k)));
    this.show(s.t[i], i, 0);
  }

  show(t, k, a) {
    const s = this.samples;
    this.state = { t, k, a };
    if (this.arm) this.arm.set(lerpPoints(s.chain, k, a));
    if (this.spheres) this.spheres.set(lerpPoses(s.poses, k, a));
    if (this.eeMarker) this.eeMarker.position.copy(s.ee[k]).lerp(s.ee[Math.min(k + 1, s.n - 1)], a);
    if (document.activeElement !== this.slider || !this.playing) this.slider.value = String(t);
    document.getElementById('time').textContent =
      `t = ${fmt(t, 6)} s / ${fmt(s.t[s.n - 1], 6)} s (sample ${k + 1} of ${s.n})`;
    this.updateCursors();
    this.render();
  }

  updateCursors() {
    const { t, k, a } = this.state;
    const s = this.samples;
    if (this.plots.length === 0) return;
    this.plots[0].setCursor(t, lerpRow(s.q, k, a));
    this.plots[1].setCursor(t, lerpRow(s.qd, k, a));
  }

  render() {
    this.orbit.apply();
    this.renderer.render(this.world, this.camera);
    for (const l of this.labels) {
      const [x, y, behind] = this.projectFull(l.at);
      const shown = this.layers[l.layer]?.object.visible !== false && !behind;
      l.span.style.display = shown ? '' : 'none';
      if (shown) {
        l.span.style.left = x + 'px';
        l.span.style.top = y + 'px';
      }
    }
  }

  projectFull(p) {
    const v = p.clone().project(this.camera);
    const size = this.renderer.getSize(new THREE.Vector2());
    return [(v.x + 1) / 2 * size.x, (1 - v.y) / 2 * size.y, v.z > 1 || v.z < -1];
  }

  setLayerVisible(name, visible) {
    const layer = this.layers[name];
    if (!layer) throw new Error('no layer ' + name);
    layer.object.visible = visible;
    if (this.layerBoxes[name]) this.layerBoxes[name].checked = visible;
    this.render();
  }

  setObstacleVisible(id, visible) {
    const object = this.obstacles.get(id);
    if (!object) throw new Error('no obstacle ' + id);
    object.visible = visible;
    if (this.obstacleBoxes.get(id)) this.obstacleBoxes.get(id).checked = visible;
    this.render();
  }

  // The obstacle's bounding box in the scene, projected: [x0, y0, x1, y1] in canvas pixels.
  obstacleScreenBox(id) {
    const object = this.obstacles.get(id);
    if (!object) throw new Error('no obstacle ' + id);
    const box = new THREE.Box3().setFromObject(object);
    const xs = [];
    const ys = [];
    for (const x of [box.min.x, box.max.x]) {
      for (const y of [box.min.y, box.max.y]) {
        for (const z of [box.min.z, box.max.z]) {
          const [px, py] = this.projectFull(new THREE.Vector3(x, y, z));
          xs.push(px);
          ys.push(py);
        }
      }
    }
    return [Math.min(...xs), Math.min(...ys), Math.max(...xs), Math.max(...ys)];
  }

  hook() {
    const v3 = (p) => new THREE.Vector3(p[0], p[1], p[2]);
    return {
      ready: true,
      data,
      threeRevision: THREE.REVISION,
      sampleCount: this.samples.n,
      armRadius: this.armRadius,
      eeColor: '#' + EE_COLOR.toString(16).padStart(6, '0'),
      layers: Object.keys(this.layers),
      obstacleIds: [...this.obstacles.keys()],
      setTime: (t) => this.setTime(t),
      setSample: (k) => this.setSample(k),
      time: () => ({ ...this.state }),
      project: (p) => this.projectFull(v3(p)).slice(0, 2),
      pixelRadius: (p, r) => {
        const c = v3(p);
        const right = new THREE.Vector3().setFromMatrixColumn(this.camera.matrixWorld, 0);
        const [x0, y0] = this.projectFull(c);
        const [x1, y1] = this.projectFull(c.clone().addScaledVector(right, r));
        return Math.hypot(x1 - x0, y1 - y0);
      },
      canvasRect: () => {
        const r = this.renderer.domElement.getBoundingClientRect();
        return { x: r.left, y: r.top, width: r.width, height: r.height };
      },
      setLayerVisible: (name, visible) => this.setLayerVisible(name, visible),
      setObstacleVisible: (id, visible) => this.setObstacleVisible(id, visible),
      toggleObstacle: (id) => this.setObstacleVisible(id, !this.obstacles.get(id)?.visible),
      obstacleScreenBox: (id) => this.obstacleScreenBox(id),
      setPlaying: (on) => this.setPlaying(on),
    };
  }
}

function start() {
  const viewer = new Viewer();
  window.geodesicView = viewer.hook();
  window.dispatchEvent(new Event('geodesic-view-ready'));
}

// Last, so that every class above is initialized before the first await returns.
try {
  THREE = await loadThree();
  start();
} catch (e) {
  fail(e);
}
