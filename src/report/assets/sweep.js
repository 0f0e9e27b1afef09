// The sweep report page (src/report/sweep_page.h), drawn from envelope.json: the critical
// speeds, one chart per setting of the axes other than speed (collision rate against speed with
// the Wilson bars, one curve per law, v_lim dashed), the replays' links and the sortable cells'
// table. Writes its self-test JSON into #hg-selftest once drawn.
(function () {
  'use strict';
  const errors = [];
  window.addEventListener('error', (e) => errors.push(String(e.message || e)));
  const data = JSON.parse(document.getElementById('hg-data').textContent);
  const env = data.envelope;
  document.getElementById('hg-title').textContent = data.title;
  document.getElementById('hg-method').textContent = 'Critical speed: ' + (env.critical_speed_method || '');
  const el = (tag, text, cls) => { const e = document.createElement(tag); if (text !== undefined) e.textContent = text; if (cls) e.className = cls; return e; };
  const fmt = (v, digits) => v === null || v === undefined ? '—' : typeof v === 'number' ? (Number.isInteger(v) ? String(v) : v.toFixed(digits === undefined ? 3 : digits)) : String(v);
  const palette = ['#3f7fbf', '#d03030', '#2e9e4f', '#9b59b6', '#e08e0b', '#16a0a0', '#7f7f7f', '#c2185b'];
  const laws = env.laws || [];
  const colour = (law) => palette[Math.max(0, laws.indexOf(law)) % palette.length];

  // Critical speeds.
  const critical = document.getElementById('hg-critical');
  const bound = (v) => typeof v === 'string' ? v : fmt(v, 2);
  {
    const head = el('tr');
    ['law', 'setting', 'v_lim [m/s]', '1 % at [m/s]', '1 %: cells below / reached', '50 % at [m/s]', '50 %: cells below / reached', '1 % / v_lim', 'logistic fit p'].forEach((h, k) => head.appendChild(el('th', h, k < 2 ? 'text' : '')));
    critical.appendChild(head);
    for (const c of env.critical_speeds || []) {
      const tr = el('tr');
      tr.appendChild(el('td', c.law, 'text'));
      tr.appendChild(el('td', c.setting || '', 'text'));
      tr.appendChild(el('td', fmt(c.v_lim_mps, 2)));
      const one = c.rate_1pct, half = c.rate_50pct;
      const show = (x) => !x ? (c.note || '—') : (typeof x.speed_mps === 'number' ? x.speed_mps.toFixed(2) : x.status) +
        ' [' + bound(x.ci95_lower_mps) + ', ' + bound(x.ci95_upper_mps) + ']';
      const cellsOf = (x) => !x ? '—' : bound(x.cells_below_mps) + ' / ' + bound(x.cells_reached_mps);
      tr.appendChild(el('td', show(one)));
      tr.appendChild(el('td', cellsOf(one)));
      tr.appendChild(el('td', show(half)));
      tr.appendChild(el('td', cellsOf(half)));
      tr.appendChild(el('td', one ? fmt(one.ratio_to_v_lim, 2) : '—'));
      const fit = c.fit;
      tr.appendChild(el('td', !fit || fit.p_value === null ? '—' : fit.p_value.toPrecision(2) + (fit.rejected ? ' (rejected)' : ''), fit && fit.rejected ? 'rejected' : ''));
      critical.appendChild(tr);
    }
  }

  // Charts: one per setting of the axes other than speed.
  const axes = env.axes || [];
  const speedAxis = axes.findIndex((a) => a.field === 'speed');
  const settingOf = (cell) => axes.filter((a, k) => k !== speedAxis).map((a) => a.field + '=' + fmt(cell.swept[a.field], 4)).join(' ');
  const settings = new Map();
  for (const cell of env.cells || []) {
    const s = settingOf(cell);
    if (!settings.has(s)) settings.set(s, []);
    settings.get(s).push(cell);
  }
  const legend = document.getElementById('hg-legend');
  for (const law of laws) { const span = el('span'); const i = el('i'); i.style.background = colour(law); span.appendChild(i); span.appendChild(document.createTextNode(law)); legend.appendChild(span); }
  const charts = document.getElementById('hg-charts');
  let chartCount = 0, curveCount = 0, pointCount = 0;
  for (const [setting, cells] of settings) {
    const box = el('div');
    box.appendChild(el('h3', setting || 'all cells'));
    const c = el('canvas'); c.width = 460; c.height = 300; box.appendChild(c); charts.appendChild(box);
    const x = c.getContext('2d');
    const speeds = cells.map((r) => speedAxis >= 0 ? r.swept.speed : r.cell);
    const vlims = cells.map((r) => r.v_lim_mps).filter((v) => typeof v === 'number');
    const lo = Math.min(...speeds, ...vlims), hi = Math.max(...speeds, ...vlims);
    const pad = (hi - lo) * 0.05 || 0.5;
    const L = 50, R = 12, T = 12, B = 36, W = c.width - L - R, H = c.height - T - B;
    const px = (v) => L + W * (v - (lo - pad)) / ((hi + pad) - (lo - pad));
    const py = (p) => T + H * (1 - p);
    x.fillStyle = '#fff'; x.fillRect(0, 0, c.width, c.height);
    x.strokeStyle = '#888'; x.strokeRect(L, T, W, H);
    x.fillStyle = '#333'; x.font = '11px sans-serif';
    for (const p of [0, 0.5, 1]) x.fillText(p.toFixed(1), 20, py(p) + 4);
    for (const v of [...new Set(speeds)]) x.fillText(String(v), px(v) - 6, T + H + 14);
    x.fillText(speedAxis >= 0 ? 'stick speed [m/s]' : 'cell', L + W / 2 - 40, c.height - 6);
    x.save(); x.translate(12, T + H / 2 + 40); x.rotate(-Math.PI / 2); x.fillText('collision rate', 0, 0); x.restore();
    x.setLineDash([5, 4]); x.strokeStyle = '#555';
    for (const v of [...new Set(vlims)]) { x.beginPath(); x.moveTo(px(v), T); x.lineTo(px(v), T + H); x.stroke(); }
    x.setLineDash([]);
    laws.forEach((law, k) => {
      const pts = cells.filter((r) => r.law === law).map((r) => ({ v: speedAxis >= 0 ? r.swept.speed : r.cell, rate: r.collision_rate })).sort((a, b) => a.v - b.v);
      if (!pts.length) return;
      const dx = (k - (laws.length - 1) / 2) * 2;  // side by side, so equal rates stay visible
      x.strokeStyle = colour(law); x.fillStyle = colour(law); x.lineWidth = 1.5;
      x.beginPath();
      pts.forEach((p, j) => { const X = px(p.v) + dx, Y = py(p.rate.estimate); if (j) x.lineTo(X, Y); else x.moveTo(X, Y); });
      x.stroke();
      for (const p of pts) {
        const X = px(p.v) + dx;
        x.beginPath(); x.moveTo(X, py(p.rate.ci95_lower)); x.lineTo(X, py(p.rate.ci95_upper)); x.stroke();
        x.beginPath(); x.arc(X, py(p.rate.estimate), 3, 0, 2 * Math.PI); x.fill();
        pointCount++;
      }
      curveCount++;
    });
    x.lineWidth = 1;
    chartCount++;
  }

  // Replays.
  const list = document.getElementById('hg-replays');
  if (!data.replays.length) list.appendChild(el('li', 'none (no run collided)'));
  for (const r of data.replays) {
    const li = el('li');
    const a = el('a', r.law + ', cell ' + r.cell + ', run ' + r.index);
    a.href = r.href;
    li.appendChild(a);
    li.appendChild(document.createTextNode(': ' + r.reason));
    list.appendChild(li);
  }

  // The cells' table, sortable.
  const fields = axes.map((a) => a.field);
  const rows = (env.cells || []).map((r) => {
    const row = { cell: r.cell, law: r.law };
    for (const f of fields) row[f] = r.swept[f];
    Object.assign(row, {
      v_lim_mps: r.v_lim_mps, runs: r.runs, collisions: r.collisions, rate: r.collision_rate.estimate,
      rate_lower: r.collision_rate.ci95_lower, rate_upper: r.collision_rate.ci95_upper,
      failures: r.failures, diverged: r.diverged,
      clearance_min_m: r.min_clearance_m ? r.min_clearance_m.min : null, clearance_p5_m: r.min_clearance_m ? r.min_clearance_m.p5 : null,
      goal_rate: r.goal_rate ? r.goal_rate.estimate : null, time_to_goal_p50_s: r.time_to_goal_s ? r.time_to_goal_s.p50 : null,
      intervention_mean: r.intervention_fraction ? r.intervention_fraction.mean : null,
      perception_failed: r.collisions_attributed ? r.collisions_attributed.perception_failed : null,
      control_failed: r.collisions_attributed ? r.collisions_attributed.control_failed : null,
    });
    return row;
  });
  const columns = ['cell', 'law', ...fields, 'v_lim_mps', 'runs', 'collisions', 'rate', 'rate_lower', 'rate_upper', 'failures', 'diverged',
    'clearance_min_m', 'clearance_p5_m', 'goal_rate', 'time_to_goal_p50_s', 'intervention_mean', 'perception_failed', 'control_failed'];
  const textColumns = new Set(['law', 'perception']);
  const table = document.getElementById('hg-cells');
  let sortKey = 'cell', ascending = true;
  function render() {
    table.textContent = '';
    const tr = el('tr');
    for (const c of columns) {
      const th = el('th', c + (c === sortKey ? (ascending ? ' ▲' : ' ▼') : ''), textColumns.has(c) ? 'text' : '');
      th.onclick = () => { if (sortKey === c) ascending = !ascending; else { sortKey = c; ascending = true; } render(); };
      tr.appendChild(th);
    }
    table.appendChild(tr);
    const sorted = rows.slice().sort((a, b) => {
      const u = a[sortKey], v = b[sortKey];
      if (u === v) return a.cell - b.cell || (a.law < b.law ? -1 : a.law > b.law ? 1 : 0);
      if (u === null || u === undefined) return 1;
      if (v === null || v === undefined) return -1;
      return (u < v ? -1 : 1) * (ascending ? 1 : -1);
    });
    for (const r of sorted) {
      const row = el('tr', undefined, r.collisions > 0 ? 'collided' : '');
      for (const c of columns) row.appendChild(el('td', fmt(r[c]), textColumns.has(c) ? 'text' : ''));
      table.appendChild(row);
    }
  }
  render();
  window.hoverguardSweepReport = { sortBy: (key, up) => { sortKey = key; ascending = up; render(); }, firstRow: () => table.rows.length > 1 ? table.rows[1].cells[0].textContent : null };
  document.getElementById('hg-selftest').textContent = JSON.stringify({
    page: 'sweep', cells: rows.length, table_rows: table.rows.length - 1, critical: (env.critical_speeds || []).length,
    charts: chartCount, curves: curveCount, points: pointCount, replays: data.replays.length, errors,
  });
})();
