// The cga-arm run view: the robot posed per frame (poses computed by cga-arm with the
// library's forward kinematics), playback, orbit/pan/zoom, and the error and torque plots.
// `THREE` is the inlined three.js; the run is the JSON of #run-data.
const D = JSON.parse(document.getElementById('run-data').textContent);
const $ = (id) => document.getElementById(id);
const NJ = D.joint_names.length;
// the tree: the joint each joint is mounted on (-1: the base), and the tool's joint
const PARENTS = D.parents || Array.from({ length: NJ }, (_, j) => j - 1);
const TOOL_BODY = D.tool_body ? D.tool_body[0] : NJ - 1;
const F = D.t.length;
const T0 = D.t[0];
const T1 = D.t[F - 1];
const PALETTE = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#8c564b', '#17becf', '#bcbd22',
  '#7f7f7f', '#e6550d', '#393b79'];
const TOOL_PATH = '#ff7f0e';
const REFERENCE = '#2ca02c';
const Z_LINE = '#7b2d8e';

// The exported state, read by the browser test (and handy in the console).
window.cgaView = { ready: false, frames: F };

const state = { frame: 0, time: T0, playing: false, speed: 1, dirty: true, last: null };

function frameAt(t) {
  let lo = 0;
  let hi = F - 1;
  if (!(t > D.t[0])) return 0;
  if (t >= D.t[hi]) return hi;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (D.t[mid] <= t) lo = mid; else hi = mid;
  }
  return lo;
}

function vec(list, k, stride, offset) {
  const i = k * stride + (offset || 0);
  return new THREE.Vector3(list[i], list[i + 1], list[i + 2]);
}

function requestedTime() {
  const m = (location.search + '&' + location.hash).match(/[?&#]t=([-+0-9.eE]+)/);
  if (!m) return null;
  const t = Number(m[1]);
  return Number.isFinite(t) ? t : null;
}

// ------------------------------------------------------------------------------------------
// The scene
// ------------------------------------------------------------------------------------------

function webglAvailable() {
  try {
    const c = document.createElement('canvas');
    return !!(c.getContext('webgl2') || c.getContext('webgl'));
  } catch (e) {
    return false;
  }
}

const up = new THREE.Vector3(D.up[0], D.up[1], D.up[2]).normalize();

function bounds() {
  const box = { min: new THREE.Vector3(0, 0, 0), max: new THREE.Vector3(0, 0, 0) };
  const add = (list) => {
    for (let i = 0; i + 2 < list.length; i += 3) {
      const p = new THREE.Vector3(list[i], list[i + 1], list[i + 2]);
      if (![p.x, p.y, p.z].every(Number.isFinite)) continue;
      box.min.min(p);
      box.max.max(p);
    }
  };
  add(D.joints);
  add(D.tool);
  add(D.reference);
  const center = box.min.clone().add(box.max).multiplyScalar(0.5);
  const size = Math.max(box.max.clone().sub(box.min).length(), 1e-3);
  return { center, size };
}

function makeScene() {
  const stage = $('stage');
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(new THREE.Color('#f4f5f7'));
  stage.prepend(renderer.domElement);

  const scene = new THREE.Scene();
  const { center, size } = bounds();
  const L = size;
  const camera = new THREE.PerspectiveCamera(40, 1, L / 500, L * 200);
  camera.up.copy(up);

  scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8f99, 2.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.copy(up.clone().multiplyScalar(3 * L).add(new THREE.Vector3(L, L, L)));
  scene.add(sun);

  // the floor: a grid through the base, normal to `up`
  const grid = new THREE.GridHelper(4 * L, 20, 0xb4bac4, 0xd5d9e0);
  grid.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), up);
  scene.add(grid);

  const r = 0.012 * L;
  const linkMat = new THREE.MeshStandardMaterial({ color: 0x8fa1b8, roughness: 0.55, metalness: 0.1 });
  const jointMat = new THREE.MeshStandardMaterial({ color: 0x39414f, roughness: 0.5 });
  const cyl = new THREE.CylinderGeometry(1, 1, 1, 24);
  const ball = new THREE.SphereGeometry(1, 24, 16);

  // links: each joint's origin from its parent's (the base for a root joint), and the tool
  // from its joint: capsules (a cylinder and the balls at the ends)
  const links = [];
  for (let i = 0; i <= NJ; i++) {
    const m = new THREE.Mesh(cyl, linkMat);
    scene.add(m);
    links.push(m);
  }
  const balls = [];
  for (let i = 0; i <= NJ; i++) {
    const m = new THREE.Mesh(ball, i === 0 ? jointMat : linkMat);
    m.scale.setScalar(i === 0 ? 1.6 * r : 1.0 * r);
    scene.add(m);
    balls.push(m);
  }
  // joint axes: an arrow through each joint origin
  const arrows = [];
  for (let j = 0; j < NJ; j++) {
    const a = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 0.14 * L,
      new THREE.Color(PALETTE[j % PALETTE.length]), 0.035 * L, 0.018 * L);
    a.position.set(0, 0, 0);
    scene.add(a);
    arrows.push(a);
  }
  // the tool: its frame, its z line, and the point (unlit, drawn over everything)
  const toolFrame = new THREE.Group();
  [[1, 0, 0, '#e41a1c'], [0, 1, 0, '#4daf4a'], [0, 0, 1, '#377eb8']].forEach(([x, y, z, c]) => {
    toolFrame.add(new THREE.ArrowHelper(new THREE.Vector3(x, y, z), new THREE.Vector3(), 0.1 * L,
      new THREE.Color(c), 0.025 * L, 0.014 * L));
  });
  scene.add(toolFrame);
  const zLineGeom = new THREE.BufferGeometry();
  zLineGeom.setAttribute('position', new THREE.Float32BufferAttribute(new Float32Array(6), 3));
  const zLine = new THREE.Line(zLineGeom, new THREE.LineBasicMaterial({ color: Z_LINE }));
  scene.add(zLine);
  const toolDot = new THREE.Mesh(ball, new THREE.MeshBasicMaterial({
    color: new THREE.Color(D.tool_colour), depthTest: false, depthWrite: false, toneMapped: false,
  }));
  toolDot.scale.setScalar(0.013 * L);
  toolDot.renderOrder = 10;
  scene.add(toolDot);

  const pathLine = (list, colour) => {
    const g = new THREE.BufferGeometry();
    const pts = new Float32Array(list.length);
    for (let i = 0; i < list.length; i++) pts[i] = Number.isFinite(list[i]) ? list[i] : 0;
    g.setAttribute('position', new THREE.Float32BufferAttribute(pts, 3));
    const l = new THREE.Line(g, new THREE.LineBasicMaterial({ color: colour }));
    scene.add(l);
    return l;
  };
  const toolPath = pathLine(D.tool, TOOL_PATH);
  let refDot = null;
  let refLine = null;
  if (D.reference.length === 3 * F) {
    pathLine(D.reference, REFERENCE);
    refDot = new THREE.Mesh(ball, new THREE.MeshBasicMaterial({ color: REFERENCE }));
    refDot.scale.setScalar(0.012 * L);
    scene.add(refDot);
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(new Float32Array(6), 3));
    refLine = new THREE.Line(g, new THREE.LineBasicMaterial({ color: REFERENCE }));
    scene.add(refLine);
  }

  const Y = new THREE.Vector3(0, 1, 0);
  function place(m, a, b, radius) {
    const d = b.clone().sub(a);
    const len = d.length();
    m.visible = len > 1e-9 && Number.isFinite(len);
    if (!m.visible) return;
    m.position.copy(a).add(b).multiplyScalar(0.5);
    m.quaternion.setFromUnitVectors(Y, d.divideScalar(len));
    m.scale.set(radius, len, radius);
  }
  function setLine(line, a, b) {
    const p = line.geometry.attributes.position;
    p.setXYZ(0, a.x, a.y, a.z);
    p.setXYZ(1, b.x, b.y, b.z);
    p.needsUpdate = true;
    line.geometry.computeBoundingSphere();
  }

  function pose(k) {
    const pts = [new THREE.Vector3(0, 0, 0)];
    for (let j = 0; j < NJ; j++) pts.push(vec(D.joints, k, 3 * NJ, 3 * j));
    const tool = vec(D.tool, k, 3);
    pts.push(tool);
    for (let i = 0; i < NJ; i++) place(links[i], pts[PARENTS[i] + 1], pts[i + 1], r);
    place(links[NJ], pts[TOOL_BODY + 1], tool, r);
    for (let i = 0; i <= NJ; i++) balls[i].position.copy(pts[i]);
    for (let j = 0; j < NJ; j++) {
      const d = vec(D.axes, k, 3 * NJ, 3 * j);
      if (d.lengthSq() > 0) arrows[j].setDirection(d.normalize());
      // centred on the joint origin
      arrows[j].position.copy(pts[j + 1]).addScaledVector(d, -0.07 * L);
    }
    const q = D.tool_rotation;
    toolFrame.position.copy(tool);
    toolFrame.quaternion.set(q[4 * k], q[4 * k + 1], q[4 * k + 2], q[4 * k + 3]);
    const z = new THREE.Vector3(0, 0, 1).applyQuaternion(toolFrame.quaternion);
    setLine(zLine, tool.clone().addScaledVector(z, -0.6 * L), tool.clone().addScaledVector(z, 0.6 * L));
    toolDot.position.copy(tool);
    toolPath.geometry.setDrawRange(0, k + 1);
    if (refDot) {
      const p = vec(D.reference, k, 3);
      const d = vec(D.reference_dir, k, 3);
      refDot.position.copy(p);
      setLine(refLine, p.clone().addScaledVector(d, -0.15 * L), p.clone().addScaledVector(d, 0.15 * L));
    }
    return tool;
  }

  // the camera: looking at the centre of everything drawn, from above and aside
  const side = Math.abs(up.z) < 0.9 ? new THREE.Vector3(0, 0, 1) : new THREE.Vector3(1, 0, 0);
  const h1 = side.clone().sub(up.clone().multiplyScalar(side.dot(up))).normalize();
  const h2 = new THREE.Vector3().crossVectors(up, h1).normalize();
  const home = {
    target: center.clone(),
    position: center.clone().add(h1.clone().multiplyScalar(0.9).add(h2.clone().multiplyScalar(0.75))
      .add(up.clone().multiplyScalar(0.55)).normalize().multiplyScalar(1.45 * L)),
  };
  const target = new THREE.Vector3();
  function resetView() {
    target.copy(home.target);
    camera.position.copy(home.position);
    camera.lookAt(target);
    state.dirty = true;
  }
  resetView();

  // orbit (left drag), pan (right or shift drag), zoom (wheel), about `target`
  const toY = new THREE.Quaternion().setFromUnitVectors(up, Y);
  const fromY = toY.clone().invert();
  function orbit(dx, dy) {
    const off = camera.position.clone().sub(target).applyQuaternion(toY);
    const s = new THREE.Spherical().setFromVector3(off);
    s.theta -= dx;
    s.phi = Math.min(Math.PI - 1e-3, Math.max(1e-3, s.phi - dy));
    off.setFromSpherical(s).applyQuaternion(fromY);
    camera.position.copy(target).add(off);
    camera.lookAt(target);
  }
  function pan(dx, dy, height) {
    const dist = camera.position.distanceTo(target);
    const perPixel = 2 * dist * Math.tan((camera.fov * Math.PI) / 360) / Math.max(height, 1);
    camera.updateMatrix();
    const right = new THREE.Vector3().setFromMatrixColumn(camera.matrix, 0);
    const camUp = new THREE.Vector3().setFromMatrixColumn(camera.matrix, 1);
    const move = right.multiplyScalar(-dx * perPixel).add(camUp.multiplyScalar(dy * perPixel));
    camera.position.add(move);
    target.add(move);
  }
  function zoom(factor) {
    const off = camera.position.clone().sub(target).multiplyScalar(factor);
    if (off.length() < L / 200 || off.length() > L * 50) return;
    camera.position.copy(target).add(off);
  }
  const el = renderer.domElement;
  let drag = null;
  el.addEventListener('contextmenu', (e) => e.preventDefault());
  el.addEventListener('pointerdown', (e) => {
    drag = { x: e.clientX, y: e.clientY, pan: e.button === 2 || e.shiftKey || e.button === 1 };
    el.setPointerCapture(e.pointerId);
  });
  el.addEventListener('pointermove', (e) => {
    if (!drag) return;
    const dx = e.clientX - drag.x;
    const dy = e.clientY - drag.y;
    drag.x = e.clientX;
    drag.y = e.clientY;
    if (drag.pan) pan(dx, dy, el.clientHeight);
    else orbit((2 * Math.PI * dx) / Math.max(el.clientHeight, 1), (2 * Math.PI * dy) / Math.max(el.clientHeight, 1));
    state.dirty = true;
  });
  const end = () => { drag = null; };
  el.addEventListener('pointerup', end);
  el.addEventListener('pointercancel', end);
  el.addEventListener('wheel', (e) => {
    e.preventDefault();
    zoom(Math.exp(Math.max(-1, Math.min(1, e.deltaY * 0.0015))));
    state.dirty = true;
  }, { passive: false });

  function resize() {
    const w = stage.clientWidth;
    const h = stage.clientHeight;
    renderer.setSize(w, h, false);
    camera.aspect = w / Math.max(h, 1);
    camera.updateProjectionMatrix();
    state.dirty = true;
  }

  function render(k) {
    const tool = pose(k);
    renderer.render(scene, camera);
    // the projection the page used, for the browser test (which projects the run's own CSV)
    const rect = el.getBoundingClientRect();
    const ndc = tool.clone().project(camera);
    window.cgaView.canvas = [rect.left, rect.top, rect.width, rect.height];
    window.cgaView.view = Array.from(camera.matrixWorldInverse.elements);
    window.cgaView.projection = Array.from(camera.projectionMatrix.elements);
    window.cgaView.tool = [tool.x, tool.y, tool.z];
    window.cgaView.toolPixel = [rect.left + ((ndc.x + 1) / 2) * rect.width,
      rect.top + ((1 - ndc.y) / 2) * rect.height];
  }

  return { render, resize, resetView };
}

// ------------------------------------------------------------------------------------------
// The plots
// ------------------------------------------------------------------------------------------

function niceStep(span, n) {
  const raw = span / Math.max(n, 1);
  const p = Math.pow(10, Math.floor(Math.log10(raw)));
  const f = raw / p;
  return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * p;
}

function fmtTick(v, step) {
  const d = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
  return v.toFixed(Math.min(d, 6));
}

function makePlot(title, unit, series, log) {
  const fig = document.createElement('figure');
  const canvas = document.createElement('canvas');
  fig.appendChild(canvas);
  $('plots').appendChild(fig);
  const P = D.plots;
  const t = P.t;
  let lo = Infinity;
  let hi = -Infinity;
  for (const s of series) {
    for (const v of s.values) {
      if (v === null || !Number.isFinite(v) || (log && v <= 0)) continue;
      lo = Math.min(lo, v);
      hi = Math.max(hi, v);
    }
  }
  if (!Number.isFinite(lo)) { lo = log ? 1e-6 : -1; hi = log ? 1 : 1; }
  if (log) { lo = Math.pow(10, Math.floor(Math.log10(lo))); hi = Math.pow(10, Math.ceil(Math.log10(hi))); if (hi <= lo) hi = lo * 10; }
  else { if (hi - lo < 1e-12) { hi += 1; lo -= 1; } const pad = 0.05 * (hi - lo); lo -= pad; hi += pad; }
  const ty = (v) => (log ? Math.log10(v) : v);
  const background = document.createElement('canvas');
  let geom = null;

  function draw() {
    const dpr = window.devicePixelRatio || 1;
    const w = canvas.clientWidth;
    const h = canvas.clientHeight;
    for (const c of [canvas, background]) { c.width = Math.round(w * dpr); c.height = Math.round(h * dpr); }
    const g = background.getContext('2d');
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.fillStyle = '#ffffff';
    g.fillRect(0, 0, w, h);
    const m = { l: 58, r: 12, t: 22, b: 30 };
    const x0 = m.l;
    const x1 = w - m.r;
    const y0 = h - m.b;
    const y1 = m.t;
    const X = (v) => x0 + ((v - T0) / Math.max(T1 - T0, 1e-12)) * (x1 - x0);
    const Yp = (v) => y0 - ((ty(v) - ty(lo)) / (ty(hi) - ty(lo))) * (y0 - y1);
    geom = { X, x0, x1, y0, y1 };
    g.font = '12px system-ui, sans-serif';
    g.strokeStyle = '#e3e6eb';
    g.fillStyle = '#5b6475';
    g.lineWidth = 1;
    // x grid
    const xs = niceStep(T1 - T0 || 1, 8);
    g.textAlign = 'center';
    g.textBaseline = 'top';
    for (let v = Math.ceil(T0 / xs) * xs; v <= T1 + 1e-9; v += xs) {
      g.beginPath(); g.moveTo(X(v), y0); g.lineTo(X(v), y1); g.stroke();
      g.fillText(fmtTick(v, xs), X(v), y0 + 4);
    }
    g.fillText('t (s)', (x0 + x1) / 2, y0 + 16);
    // y grid
    g.textAlign = 'right';
    g.textBaseline = 'middle';
    if (log) {
      for (let e = Math.round(Math.log10(lo)); e <= Math.round(Math.log10(hi)); e++) {
        const v = Math.pow(10, e);
        g.beginPath(); g.moveTo(x0, Yp(v)); g.lineTo(x1, Yp(v)); g.stroke();
        g.fillText('1e' + e, x0 - 4, Yp(v));
      }
    } else {
      const ys = niceStep(hi - lo, 5);
      for (let v = Math.ceil(lo / ys) * ys; v <= hi + 1e-12; v += ys) {
        g.beginPath(); g.moveTo(x0, Yp(v)); g.lineTo(x1, Yp(v)); g.stroke();
        g.fillText(fmtTick(v, ys), x0 - 4, Yp(v));
      }
    }
    g.strokeStyle = '#9aa3b1';
    g.strokeRect(x0, y1, x1 - x0, y0 - y1);
    // the series
    g.save();
    g.beginPath(); g.rect(x0, y1, x1 - x0, y0 - y1); g.clip();
    for (const s of series) {
      g.strokeStyle = s.colour;
      g.lineWidth = 1.3;
      g.beginPath();
      let pen = false;
      for (let i = 0; i < t.length; i++) {
        const v = s.values[i];
        if (v === null || !Number.isFinite(v) || (log && v <= 0)) { pen = false; continue; }
        const px = X(t[i]);
        const py = Yp(Math.min(Math.max(v, lo), hi));
        if (pen) g.lineTo(px, py); else g.moveTo(px, py);
        pen = true;
      }
      g.stroke();
    }
    g.restore();
    // title and legend
    g.textAlign = 'left';
    g.textBaseline = 'alphabetic';
    g.fillStyle = '#1d2330';
    g.font = '600 12px system-ui, sans-serif';
    g.fillText(title + ' (' + unit + ')', x0, 15);
    let lx = x0 + g.measureText(title + ' (' + unit + ')').width + 16;
    g.font = '12px system-ui, sans-serif';
    for (const s of series) {
      g.fillStyle = s.colour;
      g.fillRect(lx, 9, 14, 3);
      g.fillStyle = '#5b6475';
      g.fillText(s.name, lx + 18, 15);
      lx += g.measureText(s.name).width + 34;
    }
  }

  function cursor(time) {
    if (!geom) return;
    const g = canvas.getContext('2d');
    const dpr = window.devicePixelRatio || 1;
    g.setTransform(1, 0, 0, 1, 0, 0);
    g.drawImage(background, 0, 0);
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    const x = geom.X(time);
    g.strokeStyle = '#1d2330';
    g.lineWidth = 1;
    g.beginPath(); g.moveTo(x, geom.y0); g.lineTo(x, geom.y1); g.stroke();
  }

  // clicking or dragging on a plot moves the timeline
  const seekAt = (e) => {
    if (!geom) return;
    const rect = canvas.getBoundingClientRect();
    const u = (e.clientX - rect.left - geom.x0) / Math.max(geom.x1 - geom.x0, 1);
    seek(T0 + Math.min(1, Math.max(0, u)) * (T1 - T0));
  };
  let down = false;
  canvas.addEventListener('pointerdown', (e) => { down = true; canvas.setPointerCapture(e.pointerId); seekAt(e); });
  canvas.addEventListener('pointermove', (e) => { if (down) seekAt(e); });
  canvas.addEventListener('pointerup', () => { down = false; });
  return { draw, cursor };
}

// ------------------------------------------------------------------------------------------
// Playback and the page
// ------------------------------------------------------------------------------------------

let view = null;
const plots = [];

function seek(t) {
  state.time = Math.min(T1, Math.max(T0, t));
  state.frame = frameAt(state.time);
  state.dirty = true;
}

function setPlaying(on) {
  if (on && state.time >= T1) seek(T0);
  state.playing = on && F > 1;
  state.last = null;
  $('play').textContent = state.playing ? 'Pause' : 'Play';
}

function update() {
  const k = state.frame;
  $('timeline').value = String(k);
  const timed = D.plots !== null;
  $('clock').textContent = timed
    ? 't = ' + state.time.toFixed(3) + ' s'
    : 'state ' + (Math.round(D.t[k]) + 1) + ' / ' + (Math.round(T1) + 1);
  if (view) view.render(k);
  for (const p of plots) p.cursor(state.time);
  window.cgaView.t = state.time;
  window.cgaView.frame = k;
  window.cgaView.frameTime = D.t[k];
}

function loop(now) {
  if (state.playing) {
    if (state.last !== null) {
      const step = ((now - state.last) / 1000) * state.speed * (D.plots ? 1 : 10);
      seek(state.time + step);
      if (state.time >= T1) setPlaying(false);
    }
    state.last = now;
  }
  if (state.dirty) {
    state.dirty = false;
    update();
  }
  window.requestAnimationFrame(loop);
}

function legend() {
  const items = [[TOOL_PATH, 'tool path'], [Z_LINE, 'tool z line'], [D.tool_colour, 'tool point']];
  if (D.reference.length) items.splice(0, 0, [REFERENCE, 'reference']);
  $('legend').innerHTML = '';
  for (const [colour, name] of items) {
    const sw = document.createElement('span');
    sw.className = 'sw';
    sw.style.background = colour;
    $('legend').appendChild(sw);
    $('legend').appendChild(document.createTextNode(name));
  }
  const axes = document.createElement('div');
  axes.textContent = 'tool frame x, y, z: red, green, blue; joint axes: ' + D.joint_names.map((n, j) => n + (D.prismatic[j] ? ' (prismatic)' : '')).join(', ');
  $('legend').appendChild(axes);
}

function main() {
  document.title = D.title;
  $('title').textContent = D.title + ' — ' + D.robot;
  if (D.stopped) {
    $('stopped').style.display = 'block';
    $('stopped').textContent = 'This run stopped early: ' + D.stopped;
  }
  $('timeline').max = String(F - 1);
  if (webglAvailable()) {
    view = makeScene();
    legend();
  } else {
    $('message').style.display = 'flex';
    $('message').textContent = 'This browser has no WebGL: the 3-D view is not shown.';
  }
  if (D.plots) {
    const P = D.plots;
    plots.push(makePlot('tracking error', 'log scale', [
      { name: 'position (cm)', colour: '#1f77b4', values: P.e_pos },
      { name: 'orientation (deg)', colour: '#d62728', values: P.e_ang },
    ], true));
    plots.push(makePlot('joint torques', 'N·m', P.tau.map((values, j) => ({
      name: D.coordinate_names[j] || ('joint ' + (j + 1)), colour: PALETTE[j % PALETTE.length], values,
    })), false));
  }
  const layout = () => {
    if (view) view.resize();
    for (const p of plots) p.draw();
    state.dirty = true;
  };
  window.addEventListener('resize', layout);
  layout();

  $('play').addEventListener('click', () => setPlaying(!state.playing));
  $('timeline').addEventListener('input', () => {
    const k = Number($('timeline').value);
    state.time = D.t[k];
    state.frame = k;
    state.dirty = true;
  });
  $('speed').addEventListener('change', () => { state.speed = Number($('speed').value); });
  $('reset').addEventListener('click', () => { if (view) view.resetView(); });
  window.addEventListener('keydown', (e) => {
    if (e.target && e.target.tagName === 'SELECT') return;
    if (e.key === ' ') { e.preventDefault(); setPlaying(!state.playing); }
    if (e.key === 'r') { if (view) view.resetView(); }
  });
  const applyRequested = () => {
    const t = requestedTime();
    if (t !== null) { setPlaying(false); seek(t); }
  };
  window.addEventListener('hashchange', applyRequested);
  applyRequested();
  update();
  state.dirty = false;
  window.cgaView.ready = true;
  window.requestAnimationFrame(loop);
}

main();
