// The replay page of one hoverguard run (src/report/replay_page.h): the world's obstacles, the
// vehicle, its trajectory, the scans and planes per perception update, the stick and reference
// arrows, the collision or minimum-clearance point, a timeline and linked plots. Its data is the
// replay document (src/report/replay_document.h) inlined in #hg-data. After it is drawn, the page
// writes a self-test (counts, pixel statistics, errors) as JSON into #hg-selftest; with
// "#t=SECONDS" in the address it first seeks to that time (the test hook of tests/report/).
(function () {
  'use strict';
  const started = performance.now();
  const errors = [];
  window.addEventListener('error', (e) => errors.push(String(e.message || e)));

  // ---- the document's typed arrays ----
  function bytes(s) {
    const bin = atob(s);
    const u = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) u[i] = bin.charCodeAt(i);
    return u.buffer;
  }
  const f32 = (s) => new Float32Array(bytes(s));
  const f64 = (s) => new Float64Array(bytes(s));
  const i16 = (s) => new Int16Array(bytes(s));
  const i32 = (s) => new Int32Array(bytes(s));
  const u32 = (s) => new Uint32Array(bytes(s));
  const u8 = (s) => new Uint8Array(bytes(s));

  const doc = JSON.parse(document.getElementById('hg-data').textContent);
  const origin = doc.origin_m;
  const fr = doc.frames;
  const F = {
    n: fr.count, t: f64(fr.t), p: f32(fr.p), v: f32(fr.v), q: f32(fr.q), stick: f32(fr.stick),
    ref: f32(fr.ref), clearance: f32(fr.clearance), thrust: f32(fr.thrust), tilt: f32(fr.tilt_deg),
    sigmaSum: f32(fr.sigma_sum), intervening: u8(fr.intervening), sigmaStart: u32(fr.sigma_start),
    sigmaId: i32(fr.sigma_id), sigma: f32(fr.sigma), nearestId: i32(fr.nearest_id),
    groundClearance: f32(fr.ground_clearance), obstacleClearance: f32(fr.obstacle_clearance),
  };
  const nameOf = new Map(doc.obstacles.map((o) => [o.id, o.name]));
  const sc = doc.scans;
  const S = {
    n: sc.count, t: f64(sc.t), origin: f32(sc.origin), pointStart: u32(sc.point_start),
    points: i16(sc.points_cm), returnsTotal: u32(sc.returns_total), planeStart: u32(sc.plane_start),
    planeId: i32(sc.plane_id), planeN: f32(sc.plane_n), planeContact: f32(sc.plane_contact),
  };
  const speed = new Float32Array(F.n);
  let maxSpeed = 0;
  for (let i = 0; i < F.n; i++) {
    speed[i] = Math.hypot(F.v[3 * i], F.v[3 * i + 1], F.v[3 * i + 2]);
    maxSpeed = Math.max(maxSpeed, speed[i]);
  }

  // ---- the scene: NED inside a group rotated into three.js's y-up frame ----
  const view = document.getElementById('hg-view');
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  const background = new THREE.Color(0x14181f);
  renderer.setClearColor(background);
  view.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  const camera = new THREE.PerspectiveCamera(55, 1, 0.05, 20000);
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  scene.add(new THREE.HemisphereLight(0xdde8ff, 0x303028, 0.85));
  const sun = new THREE.DirectionalLight(0xffffff, 0.6);
  sun.position.set(40, 80, 30);
  scene.add(sun);
  // (north, east, down) -> three (x, y, z) = (north, -down, east): a proper rotation.
  const ned = new THREE.Group();
  ned.matrixAutoUpdate = false;
  ned.matrix.set(1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1);
  scene.add(ned);
  const toThree = (n, e, d) => new THREE.Vector3(n, -d, e);

  // Obstacles: the judge's triangles (decimated for display when large).
  let obstaclesDrawn = 0, trianglesDrawn = 0;
  const obstacleMeshes = [];
  const worldBox = new THREE.Box3();
  const palette = [0x8fa3b8, 0x9bb08a, 0xb59f86, 0x8aa7a5, 0xa48fb0, 0xb0a070];
  for (const o of doc.obstacles) {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(f32(o.vertices), 3));
    g.setIndex(new THREE.BufferAttribute(u32(o.indices), 1));
    g.computeVertexNormals();
    const ground = o.kind === 'ground' || o.kind === 'heightfield';
    const m = new THREE.Mesh(g, new THREE.MeshLambertMaterial({
      color: ground ? 0x3a4438 : palette[o.id % palette.length], side: THREE.DoubleSide,
      transparent: ground, opacity: ground ? 0.55 : 1.0 }));
    m.userData = { id: o.id, name: o.name, ground };
    ned.add(m);
    obstacleMeshes.push(m);
    obstaclesDrawn++;
    trianglesDrawn += o.indices.length ? u32(o.indices).length / 3 : 0;
    if (!ground) { g.computeBoundingBox(); worldBox.union(g.boundingBox); }
  }
  // The ground grid (NED z = 0) and the labelled NED axes at the display origin.
  const trajBox = new THREE.Box3();
  for (let i = 0; i < F.n; i++) trajBox.expandByPoint(new THREE.Vector3(F.p[3 * i], F.p[3 * i + 1], F.p[3 * i + 2]));
  const span = Math.max(20, trajBox.isEmpty() ? 20 : trajBox.getSize(new THREE.Vector3()).length() * 1.5);
  const grid = new THREE.GridHelper(Math.ceil(span / 10) * 10 * 2, Math.ceil(span / 10) * 2, 0x556070, 0x303844);
  const centre = trajBox.isEmpty() ? new THREE.Vector3() : trajBox.getCenter(new THREE.Vector3());
  grid.position.copy(toThree(Math.round(centre.x), Math.round(centre.y), -origin[2]));
  scene.add(grid);
  function label(text, colour) {
    const c = document.createElement('canvas');
    c.width = 128; c.height = 64;
    const x = c.getContext('2d');
    x.font = 'bold 40px sans-serif'; x.fillStyle = colour; x.textAlign = 'center'; x.textBaseline = 'middle';
    x.fillText(text, 64, 32);
    const s = new THREE.Sprite(new THREE.SpriteMaterial({ map: new THREE.CanvasTexture(c), depthTest: false }));
    s.scale.set(2, 1, 1);
    return s;
  }
  const axisLength = 5;
  const axisOrigin = new THREE.Vector3(F.n ? F.p[0] : 0, F.n ? F.p[1] : 0, -origin[2]);
  [['N', [1, 0, 0], '#ff5555'], ['E', [0, 1, 0], '#55dd55'], ['D', [0, 0, 1], '#5599ff']].forEach(([name, dir, col]) => {
    const d = new THREE.Vector3(dir[0], dir[1], dir[2]);
    ned.add(new THREE.ArrowHelper(d, axisOrigin, axisLength, new THREE.Color(col).getHex(), 0.8, 0.4));
    const s = label(name, col);
    s.position.copy(axisOrigin.clone().addScaledVector(d, axisLength + 0.8));
    ned.add(s);
  });

  // X-ray (key x): obstacles translucent, to see inside rooms and buildings. On at the start when
  // an obstacle roofs the start (its box holds the start's north/east and reaches above it).
  const xrayBox = document.getElementById('hg-xray');
  function setXray(on) {
    xrayBox.checked = on;
    for (const m of obstacleMeshes) {
      if (m.userData.ground) continue;
      m.material.transparent = on; m.material.opacity = on ? 0.3 : 1.0; m.material.depthWrite = !on;
      m.material.needsUpdate = true;
    }
  }
  let roofed = false;
  if (F.n) {
    for (const m of obstacleMeshes) {
      if (m.userData.ground) continue;
      const b = m.geometry.boundingBox || (m.geometry.computeBoundingBox(), m.geometry.boundingBox);
      if (F.p[0] >= b.min.x && F.p[0] <= b.max.x && F.p[1] >= b.min.y && F.p[1] <= b.max.y && b.min.z < F.p[2]) roofed = true;
    }
  }
  setXray(roofed);
  xrayBox.onchange = () => setXray(xrayBox.checked);

  // Trajectory, coloured by speed or by intervention.
  const trajGeometry = new THREE.BufferGeometry();
  trajGeometry.setAttribute('position', new THREE.BufferAttribute(F.p, 3));
  const trajColours = new Float32Array(3 * F.n);
  trajGeometry.setAttribute('color', new THREE.BufferAttribute(trajColours, 3));
  ned.add(new THREE.Line(trajGeometry, new THREE.LineBasicMaterial({ vertexColors: THREE.VertexColors })));
  const ramp = (x) => new THREE.Color().setHSL((1 - Math.min(1, Math.max(0, x))) * 0.66, 0.9, 0.55);
  let colourMode = 'speed';
  function colourTrajectory() {
    for (let i = 0; i < F.n; i++) {
      const c = colourMode === 'speed' ? ramp(maxSpeed > 0 ? speed[i] / maxSpeed : 0)
                                       : new THREE.Color(F.intervening[i] ? 0xff8c1a : 0x4aa3ff);
      trajColours[3 * i] = c.r; trajColours[3 * i + 1] = c.g; trajColours[3 * i + 2] = c.b;
    }
    trajGeometry.attributes.color.needsUpdate = true;
    document.getElementById('hg-legend').innerHTML = colourMode === 'speed'
      ? '<span style="background:#3355ff"></span>0 m/s &nbsp;<span style="background:#ff3030"></span>' + maxSpeed.toFixed(1) + ' m/s'
      : '<span style="background:#4aa3ff"></span>pilot alone &nbsp;<span style="background:#ff8c1a"></span>law intervening';
    document.getElementById('hg-legend').innerHTML +=
      '<br><span style="background:#ffd23f"></span>stick ẋ_ξ &nbsp;<span style="background:#3fe0ff"></span>reference ẋ_r' +
      '<br><span style="background:#e04cff"></span>planes (normal length ∝ σᵢ) &nbsp;<span style="background:#ffffff"></span>lidar returns';
  }

  // Goal.
  if (doc.goal) {
    const g = new THREE.Mesh(new THREE.SphereGeometry(doc.goal.radius_m, 24, 16),
      new THREE.MeshBasicMaterial({ color: 0x40ff80, transparent: true, opacity: 0.25, depthWrite: false }));
    g.position.set(doc.goal.p[0], doc.goal.p[1], doc.goal.p[2]);
    ned.add(g);
    const s = label('goal', '#40ff80');
    s.position.set(doc.goal.p[0], doc.goal.p[1], doc.goal.p[2] - doc.goal.radius_m - 0.8);
    ned.add(s);
  }

  // The event: the first contact, or the minimum-clearance point.
  const ev = doc.event;
  if (ev.kind !== 'none') {
    const colour = ev.kind === 'collision' ? 0xff2020 : 0xffa020;
    const m = new THREE.Mesh(new THREE.SphereGeometry(0.15, 16, 12), new THREE.MeshBasicMaterial({ color: colour }));
    m.position.set(ev.p[0], ev.p[1], ev.p[2]);
    ned.add(m);
    const lg = new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(...ev.p), new THREE.Vector3(...ev.vehicle_p)]);
    ned.add(new THREE.Line(lg, new THREE.LineBasicMaterial({ color: colour })));
    const s = label(ev.kind === 'collision' ? 'hit' : 'min', ev.kind === 'collision' ? '#ff4040' : '#ffb040');
    s.position.set(ev.p[0], ev.p[1], ev.p[2] - 0.9);
    ned.add(s);
  }

  // The vehicle: its collision shape's bounding sphere, arms along body x and y, nose on +x.
  const vehicle = new THREE.Group();
  const radius = doc.vehicle.radius_m;
  vehicle.add(new THREE.Mesh(new THREE.SphereGeometry(radius, 20, 14),
    new THREE.MeshLambertMaterial({ color: 0xe8e8f0, transparent: true, opacity: 0.35, depthWrite: false })));
  const armX = new THREE.Mesh(new THREE.BoxGeometry(2.2 * radius, 0.06, 0.06), new THREE.MeshLambertMaterial({ color: 0xff4444 }));
  const armY = new THREE.Mesh(new THREE.BoxGeometry(0.06, 2.2 * radius, 0.06), new THREE.MeshLambertMaterial({ color: 0xdddddd }));
  const nose = new THREE.Mesh(new THREE.ConeGeometry(0.08, 0.25, 10), new THREE.MeshLambertMaterial({ color: 0xff4444 }));
  nose.rotation.z = -Math.PI / 2;
  nose.position.x = 1.2 * radius;
  const belly = new THREE.Mesh(new THREE.BoxGeometry(0.05, 0.05, 0.5 * radius), new THREE.MeshLambertMaterial({ color: 0x5599ff }));
  belly.position.z = 0.25 * radius;  // body +z: down
  vehicle.add(armX, armY, nose, belly);
  ned.add(vehicle);
  const stickArrow = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 1, 0xffd23f, 0.3, 0.15);
  const refArrow = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 1, 0x3fe0ff, 0.3, 0.15);
  ned.add(stickArrow, refArrow);

  // Per perception update: the returns (subsampled) and the planes.
  const pointGeometry = new THREE.BufferGeometry();
  const maxPoints = S.n ? Math.max(...Array.from({ length: S.n }, (_, k) => S.pointStart[k + 1] - S.pointStart[k])) : 0;
  const pointBuffer = new Float32Array(3 * Math.max(1, maxPoints));
  pointGeometry.setAttribute('position', new THREE.BufferAttribute(pointBuffer, 3));
  pointGeometry.setDrawRange(0, 0);
  const cloud = new THREE.Points(pointGeometry, new THREE.PointsMaterial({ color: 0xffffff, size: 0.08 }));
  cloud.frustumCulled = false;
  ned.add(cloud);
  const planeGroup = new THREE.Group();
  ned.add(planeGroup);
  const patchGeometry = new THREE.PlaneGeometry(2, 2);
  const patchMaterial = new THREE.MeshBasicMaterial({ color: 0xe04cff, transparent: true, opacity: 0.3, side: THREE.DoubleSide, depthWrite: false });
  const planePool = [];
  function planeWidget(k) {
    while (planePool.length <= k) {
      const g = new THREE.Group();
      const patch = new THREE.Mesh(patchGeometry, patchMaterial);
      const arrow = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 1, 0xe04cff, 0.25, 0.12);
      g.add(patch, arrow);
      g.userData = { patch, arrow };
      planeGroup.add(g);
      planePool.push(g);
    }
    return planePool[k];
  }
  const zAxis = new THREE.Vector3(0, 0, 1);

  // ---- state at a time ----
  function frameAt(t) {  // the last frame at or before t
    let lo = 0, hi = F.n - 1;
    if (F.n === 0 || t <= F.t[0]) return 0;
    while (lo < hi) { const mid = (lo + hi + 1) >> 1; if (F.t[mid] <= t) lo = mid; else hi = mid - 1; }
    return lo;
  }
  function scanAt(t) {
    let lo = -1, hi = S.n - 1;
    while (lo < hi) { const mid = (lo + hi + 1) >> 1; if (S.t[mid] <= t) lo = mid; else hi = mid - 1; }
    return lo;
  }
  function sigmaOf(frame, id) {
    for (let k = F.sigmaStart[frame]; k < F.sigmaStart[frame + 1]; k++) if (F.sigmaId[k] === id) return F.sigma[k];
    return 0;
  }
  function setArrow(arrow, at, x, y, z) {
    const len = Math.hypot(x, y, z);
    arrow.position.copy(at);
    arrow.visible = len > 1e-3;
    if (arrow.visible) { arrow.setDirection(new THREE.Vector3(x / len, y / len, z / len)); arrow.setLength(len, Math.min(0.3, 0.4 * len), Math.min(0.15, 0.2 * len)); }
  }

  const metres = (v) => (isNaN(v) ? '—' : v.toFixed(2) + ' m');
  const oc = doc.outcome || { kind: '?' };
  const outcomeText = 'outcome (goal_status): ' + oc.kind.replace('_', ' ') +
    (oc.kind === 'stuck' ? ' at t = ' + oc.t.toFixed(1) + ' s, ' + oc.goal_distance_m.toFixed(1) + ' m from the goal, before ' + oc.nearest_object
      : oc.kind === 'timeout' && oc.goal_distance_m !== null ? ' (' + oc.goal_distance_m.toFixed(1) + ' m from the goal)' : '');
  let current = 0, shownScan = -2;
  const info = document.getElementById('hg-info');
  function show(i) {
    current = Math.max(0, Math.min(F.n - 1, i));
    if (F.n === 0) return;
    const at = new THREE.Vector3(F.p[3 * current], F.p[3 * current + 1], F.p[3 * current + 2]);
    vehicle.position.copy(at);
    vehicle.quaternion.set(F.q[4 * current + 1], F.q[4 * current + 2], F.q[4 * current + 3], F.q[4 * current]);
    setArrow(stickArrow, at, F.stick[3 * current], F.stick[3 * current + 1], F.stick[3 * current + 2]);
    setArrow(refArrow, at, F.ref[3 * current], F.ref[3 * current + 1], F.ref[3 * current + 2]);
    const t = F.t[current];
    const s = scanAt(t);
    const lines = [];
    if (s !== shownScan) {
      shownScan = s;
      let count = 0;
      if (s >= 0) {
        const o = [S.origin[3 * s], S.origin[3 * s + 1], S.origin[3 * s + 2]];
        for (let k = S.pointStart[s]; k < S.pointStart[s + 1]; k++, count++) {
          for (let a = 0; a < 3; a++) pointBuffer[3 * count + a] = o[a] + S.points[3 * k + a] / 100;
        }
      }
      pointGeometry.setDrawRange(0, count);
      pointGeometry.attributes.position.needsUpdate = true;
    }
    planePool.forEach((g) => { g.visible = false; });
    if (s >= 0) {
      for (let k = S.planeStart[s], j = 0; k < S.planeStart[s + 1]; k++, j++) {
        const w = planeWidget(j);
        const n = new THREE.Vector3(S.planeN[3 * k], S.planeN[3 * k + 1], S.planeN[3 * k + 2]);
        const c = new THREE.Vector3(S.planeContact[3 * k], S.planeContact[3 * k + 1], S.planeContact[3 * k + 2]);
        const sigma = sigmaOf(current, S.planeId[k]);
        w.visible = true;
        w.userData.patch.position.copy(c);
        w.userData.patch.quaternion.setFromUnitVectors(zAxis, n);
        w.userData.arrow.position.copy(c);
        w.userData.arrow.setDirection(n);
        w.userData.arrow.setLength(0.5 + sigma, 0.25, 0.12);
        lines.push('  plane ' + S.planeId[k] + ': n = (' + n.x.toFixed(2) + ', ' + n.y.toFixed(2) + ', ' + n.z.toFixed(2) + '), σ = ' + sigma.toFixed(3) + ' m/s');
      }
    }
    const run = doc.run;
    const clearance = F.clearance[current];
    info.textContent =
      'mission ' + run.mission + ', law ' + run.law + ', ' + run.perception_mode + ', seed ' + run.seed + '\n' +
      't = ' + t.toFixed(2) + ' s   position NED (' + (origin[0] + at.x).toFixed(2) + ', ' + (origin[1] + at.y).toFixed(2) + ', ' + (origin[2] + at.z).toFixed(2) + ') m\n' +
      'speed ' + speed[current].toFixed(2) + ' m/s   clearance ' + (isNaN(clearance) ? '—' : clearance.toFixed(2) + ' m') +
      ' (ground ' + metres(F.groundClearance[current]) + ', obstacles ' + metres(F.obstacleClearance[current]) + ')\n' +
      'nearest: ' + (F.nearestId[current] >= 0 ? nameOf.get(F.nearestId[current]) + ' (object ' + F.nearestId[current] + ')' : 'nothing within reach') +
      '   tilt ' + F.tilt[current].toFixed(1) + '°   thrust ' + F.thrust[current].toFixed(1) + ' N\n' +
      '|Σσᵢnᵢ| ' + F.sigmaSum[current].toFixed(3) + ' m/s' + (F.intervening[current] ? '   (law intervening)' : '') + '\n' +
      (s >= 0 ? 'scan at t = ' + S.t[s].toFixed(2) + ' s: ' + S.returnsTotal[s] + ' returns (' + (S.pointStart[s + 1] - S.pointStart[s]) + ' drawn), ' + (S.planeStart[s + 1] - S.planeStart[s]) + ' planes\n' : 'no scan yet\n') +
      lines.join('\n') + (lines.length ? '\n' : '') +
      (ev.kind === 'collision' ? 'COLLISION at t = ' + ev.t.toFixed(3) + ' s with ' + ev.object_name + ' (object ' + ev.object_id + ')'
        : ev.kind === 'min_clearance' ? 'min clearance ' + ev.clearance_m.toFixed(3) + ' m at t = ' + ev.t.toFixed(2) + ' s, ' + ev.object_name : 'nothing came within the clearance radius') + '\n' + outcomeText;
    scrub.value = String(current);
    timeLabel.textContent = t.toFixed(2) + ' / ' + (F.n ? F.t[F.n - 1] : 0).toFixed(2) + ' s';
    if (follow.checked) {
      const target = toThree(at.x, at.y, at.z);
      camera.position.add(target.clone().sub(controls.target));
      controls.target.copy(target);
    }
    drawCursors();
  }

  // ---- timeline ----
  const scrub = document.getElementById('hg-scrub');
  const timeLabel = document.getElementById('hg-time');
  const follow = document.getElementById('hg-follow');
  const playButton = document.getElementById('hg-play');
  const speedSelect = document.getElementById('hg-speed');
  const colourSelect = document.getElementById('hg-colour');
  scrub.max = String(Math.max(0, F.n - 1));
  let playing = false, playTime = 0, lastTick = 0;
  function setPlaying(on) {
    playing = on;
    playButton.innerHTML = on ? '&#10074;&#10074;' : '&#9654;';
    if (on) { if (current >= F.n - 1) show(0); playTime = F.t[current]; lastTick = performance.now(); }
  }
  playButton.onclick = () => setPlaying(!playing);
  scrub.oninput = () => { setPlaying(false); show(Number(scrub.value)); };
  colourSelect.onchange = () => { colourMode = colourSelect.value; colourTrajectory(); };
  document.getElementById('hg-event').onclick = () => { if (ev.kind !== 'none') { setPlaying(false); show(frameAt(ev.t)); } };
  window.addEventListener('keydown', (e) => {
    if (e.target && e.target.tagName === 'SELECT') return;
    const step = e.shiftKey ? Math.max(1, frameAt(F.t[current] + 1) - current) : 1;
    if (e.key === ' ') { setPlaying(!playing); e.preventDefault(); }
    else if (e.key === 'ArrowRight') { setPlaying(false); show(current + step); e.preventDefault(); }
    else if (e.key === 'ArrowLeft') { setPlaying(false); show(current - step); e.preventDefault(); }
    else if (e.key === 'Home') { setPlaying(false); show(0); }
    else if (e.key === 'End') { setPlaying(false); show(F.n - 1); }
    else if (e.key === '+' || e.key === '=') { speedSelect.selectedIndex = Math.min(speedSelect.options.length - 1, speedSelect.selectedIndex + 1); }
    else if (e.key === '-') { speedSelect.selectedIndex = Math.max(0, speedSelect.selectedIndex - 1); }
    else if (e.key === 'f') { follow.checked = !follow.checked; }
    else if (e.key === 'x') { setXray(!xrayBox.checked); }
    else if (e.key === 'c') { colourSelect.selectedIndex = 1 - colourSelect.selectedIndex; colourSelect.onchange(); }
    else if (e.key === 'e') { document.getElementById('hg-event').onclick(); }
  });

  // ---- linked plots ----
  const plotSpecs = [
    ['clearance [m]', F.clearance], ['obstacle clearance [m]', F.obstacleClearance], ['speed [m/s]', speed], ['|Σσᵢnᵢ| [m/s]', F.sigmaSum],
    ['tilt [deg]', F.tilt], ['thrust [N]', F.thrust],
  ];
  const plotsDiv = document.getElementById('hg-plots');
  const plots = plotSpecs.map(([name, y]) => {
    const canvas = document.createElement('canvas');
    plotsDiv.appendChild(canvas);
    const plot = { name, y, canvas, base: null, drawnPixels: 0 };
    canvas.onmousedown = canvas.onmousemove = (e) => {
      if (e.type === 'mousemove' && !(e.buttons & 1)) return;
      const r = canvas.getBoundingClientRect();
      const t0 = F.n ? F.t[0] : 0, t1 = F.n ? F.t[F.n - 1] : 1;
      setPlaying(false);
      show(frameAt(t0 + (t1 - t0) * (e.clientX - r.left - 36) / Math.max(1, r.width - 44)));
    };
    return plot;
  });
  function drawPlot(plot) {
    const c = plot.canvas;
    c.width = Math.max(100, c.clientWidth || 200);
    c.height = Math.max(100, c.clientHeight || 210);
    const x = c.getContext('2d');
    x.fillStyle = '#14181f'; x.fillRect(0, 0, c.width, c.height);
    let lo = Infinity, hi = -Infinity;
    for (const v of plot.y) if (isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
    if (!isFinite(lo)) { lo = 0; hi = 1; }
    if (hi - lo < 1e-9) { hi = lo + 1; }
    plot.lo = lo; plot.hi = hi;
    const L = 36, R = 8, T = 18, B = 16, W = c.width - L - R, H = c.height - T - B;
    const t0 = F.n ? F.t[0] : 0, t1 = F.n > 1 ? F.t[F.n - 1] : t0 + 1;
    plot.px = (t) => L + W * (t - t0) / (t1 - t0);
    x.strokeStyle = '#39414d'; x.strokeRect(L, T, W, H);
    x.fillStyle = '#aab4c0'; x.font = '11px sans-serif';
    x.fillText(plot.name, L + 4, 12);
    x.fillText(hi.toPrecision(3), 2, T + 8); x.fillText(lo.toPrecision(3), 2, T + H);
    x.fillText(t0.toFixed(0) + ' s', L, c.height - 3); x.fillText(t1.toFixed(0) + ' s', L + W - 28, c.height - 3);
    x.strokeStyle = '#6cc4ff'; x.lineWidth = 1.2; x.beginPath();
    let pen = false;
    for (let i = 0; i < F.n; i++) {
      const v = plot.y[i];
      if (!isFinite(v)) { pen = false; continue; }
      const X = plot.px(F.t[i]), Y = T + H * (1 - (v - lo) / (hi - lo));
      if (pen) x.lineTo(X, Y); else x.moveTo(X, Y);
      pen = true;
    }
    x.stroke();
    plot.base = x.getImageData(0, 0, c.width, c.height);
    let differing = 0;  // the self-test's proof that the curve was drawn
    const d = plot.base.data;
    for (let k = 0; k < d.length; k += 4) if (Math.abs(d[k] - 108) < 30 && Math.abs(d[k + 2] - 255) < 40) differing++;
    plot.drawnPixels = differing;
  }
  function drawCursors() {
    for (const plot of plots) {
      if (!plot.base) continue;
      const x = plot.canvas.getContext('2d');
      x.putImageData(plot.base, 0, 0);
      if (F.n === 0) continue;
      const X = plot.px(F.t[current]);
      x.strokeStyle = '#ffcc33'; x.lineWidth = 1; x.beginPath(); x.moveTo(X, 18); x.lineTo(X, plot.canvas.height - 16); x.stroke();
      const v = plot.y[current];
      x.fillStyle = '#ffcc33'; x.font = '11px sans-serif';
      x.fillText(isFinite(v) ? v.toPrecision(4) : '—', Math.min(X + 3, plot.canvas.width - 50), 30);
    }
  }

  // ---- layout and the render loop ----
  function resize() {
    const w = view.clientWidth || 800, h = view.clientHeight || 500;
    renderer.setSize(w, h);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    plots.forEach(drawPlot);
    drawCursors();
  }
  window.addEventListener('resize', resize);
  // Initial camera: behind and above the start, looking at it, the whole path in view.
  if (F.n) {
    const start = toThree(F.p[0], F.p[1], F.p[2]);
    controls.target.copy(start);
    camera.position.copy(start).add(new THREE.Vector3(-Math.max(8, span * 0.25), Math.max(6, span * 0.2), Math.max(4, span * 0.15)));
  } else {
    camera.position.set(-20, 15, 10);
  }
  controls.update();
  colourTrajectory();
  resize();
  show(0);
  function animate(now) {
    requestAnimationFrame(animate);
    if (playing && F.n) {
      playTime += (now - lastTick) / 1000 * Number(speedSelect.value);
      lastTick = now;
      const i = frameAt(playTime);
      if (i !== current) show(i);
      if (i >= F.n - 1) setPlaying(false);
    }
    controls.update();
    renderer.render(scene, camera);
  }

  // ---- the self-test (tests/report/): seek to #t=, draw once, count what is shown ----
  const hash = /[#&]t=([0-9.eE+-]+)/.exec(location.hash);
  if (hash) show(frameAt(Number(hash[1])));
  controls.update();
  renderer.render(scene, camera);
  const gl = renderer.getContext();
  const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
  const pixels = new Uint8Array(4 * w * h);
  gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
  let nonBackground = 0;
  const br = Math.round(background.r * 255), bg = Math.round(background.g * 255), bb = Math.round(background.b * 255);
  for (let k = 0; k < pixels.length; k += 4) {
    if (Math.abs(pixels[k] - br) + Math.abs(pixels[k + 1] - bg) + Math.abs(pixels[k + 2] - bb) > 24) nonBackground++;
  }
  const p = F.n ? [origin[0] + F.p[3 * current], origin[1] + F.p[3 * current + 1], origin[2] + F.p[3 * current + 2]] : null;
  const selftest = {
    page: 'replay',
    obstacles: obstaclesDrawn, triangles: trianglesDrawn, frames: F.n, scans: S.n,
    planes: S.n ? S.planeStart[S.n] : 0, points: S.n ? S.pointStart[S.n] : 0,
    seek: hash ? Number(hash[1]) : null, frame: current, t: F.n ? F.t[current] : null, position_m: p,
    xray: xrayBox.checked, canvas_pixels: w * h, canvas_non_background: nonBackground,
    plots: plots.map((pl) => ({ name: pl.name, drawn_pixels: pl.drawnPixels })),
    build_ms: performance.now() - started, errors,
  };
  window.hoverguardReplay = { seek: (t) => show(frameAt(t)), selftest };
  document.getElementById('hg-selftest').textContent = JSON.stringify(selftest);
  requestAnimationFrame(animate);
})();
