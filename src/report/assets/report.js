// The batch report page (src/report/batch_page.h): groups with their collision rate and Wilson
// interval, a clearance histogram, a speed-versus-clearance scatter, the sortable runs table and
// the replays' links. Writes its self-test JSON into #hg-selftest once drawn.
(function () {
  'use strict';
  const errors = [];
  window.addEventListener('error', (e) => errors.push(String(e.message || e)));
  const data = JSON.parse(document.getElementById('hg-data').textContent);
  document.getElementById('hg-title').textContent = data.title;
  const el = (tag, text, cls) => { const e = document.createElement(tag); if (text !== undefined) e.textContent = text; if (cls) e.className = cls; return e; };
  const fmt = (v, digits) => v === null || v === undefined ? '—' : typeof v === 'number' ? (Number.isInteger(v) ? String(v) : v.toFixed(digits === undefined ? 3 : digits)) : String(v);

  // Groups.
  const groups = document.getElementById('hg-groups');
  const head = el('tr');
  ['perception', 'law', 'runs', 'collisions', 'rate', '95 % interval', 'failures'].forEach((h, k) => head.appendChild(el('th', h, k < 2 ? 'text' : '')));
  groups.appendChild(head);
  for (const g of data.groups) {
    const tr = el('tr');
    tr.appendChild(el('td', g.perception, 'text'));
    tr.appendChild(el('td', g.law, 'text'));
    tr.appendChild(el('td', String(g.runs)));
    tr.appendChild(el('td', String(g.collisions)));
    tr.appendChild(el('td', g.rate.toFixed(4)));
    tr.appendChild(el('td', '[' + g.lower.toFixed(4) + ', ' + g.upper.toFixed(4) + ']'));
    tr.appendChild(el('td', String(g.failures)));
    groups.appendChild(tr);
  }

  // Replays.
  const list = document.getElementById('hg-replays');
  if (!data.replays.length) list.appendChild(el('li', 'none (no run collided or came near an obstacle)'));
  for (const r of data.replays) {
    const li = el('li');
    const a = el('a', 'run ' + r.index + ' (' + r.law + ')');
    a.href = r.href;
    li.appendChild(a);
    li.appendChild(document.createTextNode(': ' + r.reason));
    list.appendChild(li);
  }

  // Figures (plain canvas).
  const clearances = data.runs.map((r) => r.min_clearance_m).filter((v) => typeof v === 'number' && isFinite(v));
  function axes(x, c, xlo, xhi, ylo, yhi, xlabel, ylabel) {
    const L = 50, R = 12, T = 12, B = 36, W = c.width - L - R, H = c.height - T - B;
    x.fillStyle = '#fff'; x.fillRect(0, 0, c.width, c.height);
    x.strokeStyle = '#888'; x.strokeRect(L, T, W, H);
    x.fillStyle = '#333'; x.font = '11px sans-serif';
    x.fillText(xlo.toPrecision(3), L, T + H + 14); x.fillText(xhi.toPrecision(3), L + W - 30, T + H + 14);
    x.fillText(yhi.toPrecision(3), 4, T + 10); x.fillText(ylo.toPrecision(3), 4, T + H);
    x.fillText(xlabel, L + W / 2 - 40, c.height - 6);
    x.save(); x.translate(12, T + H / 2 + 30); x.rotate(-Math.PI / 2); x.fillText(ylabel, 0, 0); x.restore();
    return { px: (v) => L + W * (v - xlo) / (xhi - xlo || 1), py: (v) => T + H * (1 - (v - ylo) / (yhi - ylo || 1)), L, T, W, H };
  }
  let bars = 0, dots = 0;
  {
    const c = document.getElementById('hg-histogram'), x = c.getContext('2d');
    const lo = clearances.length ? Math.min(...clearances) : 0, hi = clearances.length ? Math.max(...clearances) : 1;
    const bins = Math.max(5, Math.min(40, Math.ceil(Math.sqrt(clearances.length))));
    const width = (hi - lo) / bins || 1;
    const counts = new Array(bins).fill(0);
    for (const v of clearances) counts[Math.min(bins - 1, Math.floor((v - lo) / width))]++;
    const a = axes(x, c, lo, lo + bins * width, 0, Math.max(1, ...counts), 'minimum clearance [m]', 'runs');
    x.fillStyle = '#3f7fbf';
    counts.forEach((n, k) => { if (n) { bars++; x.fillRect(a.px(lo + k * width) + 1, a.py(n), a.px(lo + (k + 1) * width) - a.px(lo + k * width) - 2, a.py(0) - a.py(n)); } });
    if (lo < 0) { x.strokeStyle = '#d03030'; x.beginPath(); x.moveTo(a.px(0), a.T); x.lineTo(a.px(0), a.T + a.H); x.stroke(); }
  }
  {
    const c = document.getElementById('hg-scatter'), x = c.getContext('2d');
    const pts = data.runs.filter((r) => typeof r.min_clearance_m === 'number' && typeof r.max_speed_mps === 'number');
    const xs = pts.map((r) => r.min_clearance_m), ys = pts.map((r) => r.max_speed_mps);
    const a = axes(x, c, xs.length ? Math.min(...xs) : 0, xs.length ? Math.max(...xs) : 1, 0, ys.length ? Math.max(...ys) : 1, 'minimum clearance [m]', 'largest speed [m/s]');
    for (const r of pts) {
      x.fillStyle = r.collided ? '#d03030' : '#3f7fbf';
      x.beginPath(); x.arc(a.px(r.min_clearance_m), a.py(r.max_speed_mps), 3.5, 0, 2 * Math.PI); x.fill();
      dots++;
    }
  }

  // The runs table, sortable.
  const columns = ['index', 'law', 'perception_mode', 'seed', 'completed', 'failure', 'collided', 'obstacle',
    'min_clearance_m', 'min_clearance_time_s', 'max_speed_mps', 'goal_reached', 'goal_status', 'time_to_goal_s', 'stuck',
    'intervention_fraction', 'max_tilt_deg'];
  const textColumns = new Set(['law', 'perception_mode', 'seed', 'failure', 'obstacle', 'goal_status']);
  const table = document.getElementById('hg-runs');
  const replayOf = new Map(data.replays.map((r) => [r.index + '/' + r.law, r.href]));
  let sortKey = 'index', ascending = true;
  function render() {
    table.textContent = '';
    const tr = el('tr');
    for (const c of columns) {
      const th = el('th', c + (c === sortKey ? (ascending ? ' ▲' : ' ▼') : ''), textColumns.has(c) ? 'text' : '');
      th.onclick = () => { if (sortKey === c) ascending = !ascending; else { sortKey = c; ascending = true; } render(); };
      tr.appendChild(th);
    }
    tr.appendChild(el('th', 'replay', 'text'));
    table.appendChild(tr);
    const rows = data.runs.slice().sort((a, b) => {
      const u = a[sortKey], v = b[sortKey];
      if (u === v) return a.index - b.index;
      if (u === null || u === undefined) return 1;
      if (v === null || v === undefined) return -1;
      return (u < v ? -1 : 1) * (ascending ? 1 : -1);
    });
    for (const r of rows) {
      const row = el('tr', undefined, r.collided ? 'collided' : r.completed === false ? 'failed' : '');
      for (const c of columns) row.appendChild(el('td', fmt(r[c]), textColumns.has(c) ? 'text' : ''));
      const td = el('td', '', 'text');
      const href = replayOf.get(r.index + '/' + r.law);
      if (href) { const a = el('a', 'replay'); a.href = href; td.appendChild(a); }
      row.appendChild(td);
      table.appendChild(row);
    }
  }
  render();
  window.hoverguardReport = { sortBy: (key, up) => { sortKey = key; ascending = up; render(); } };
  document.getElementById('hg-selftest').textContent = JSON.stringify({
    page: 'report', runs: data.runs.length, table_rows: table.rows.length - 1, groups: data.groups.length,
    replays: data.replays.length, histogram_bars: bars, scatter_dots: dots, errors,
  });
})();
