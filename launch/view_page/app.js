// Live view of the HPP emulator (launch/live_view.h). Live: /api/events (Server-Sent Events) hands
// what is new a few times a second. Replay (hpp_view): /api/state once, /api/assets?t= for the
// slider. Charts are drawn on canvas; no library.
"use strict";

const view = {
  meta: null,
  live: true,
  series: {},        // name -> {t: [], v: []}
  simT: 0,
  cursorT: null,     // replay: the slider's time
  events: [],        // scenario events + markers
  assetCells: {},    // id -> {p, pa, up, dn, soc, st, age, pd}
  finished: false,
  updates: 0,
};
window.hppView = view;  // for the browser test and the curious

const STATUS = ["OK", "DERATED", "LIMITED", "TRIPPED", "FAULT"];
const COLORS = { p: "#1f77b4", ref: "#d62728", est: "#7fd18b", truth: "#111", f: "#1f4e8c" };
const $ = (id) => document.getElementById(id);
const fmt = (v, d) => (v === null || v === undefined || !isFinite(v) ? "-" : Number(v).toFixed(d));

function seriesOf(name) {
  if (!view.series[name]) view.series[name] = { t: [], v: [] };
  return view.series[name];
}

// ---- charts -----------------------------------------------------------------------------------

const charts = [];  // {canvas, lines: [{name, color, label}], hlines, yPad}

function addChart(canvasId, legendId, lines, extra) {
  const c = { canvas: $(canvasId), lines, hlines: [], minSpan: 0.1, ...extra };
  charts.push(c);
  $(legendId).innerHTML = lines.map((l) => `<span><i style="background:${l.color}"></i>${l.label}</span>`).join("");
  return c;
}

// Points of one series within [t0, t1], thinned to about two per pixel column (min and max).
function visible(s, t0, t1, width) {
  let lo = 0, hi = s.t.length;
  while (lo < hi) { const m = (lo + hi) >> 1; if (s.t[m] < t0) lo = m + 1; else hi = m; }
  const start = Math.max(0, lo - 1);
  const out = [];
  const n = s.t.length;
  const perPx = (t1 - t0) / Math.max(1, width);
  let k = start;
  while (k < n && s.t[k] <= t1) {
    const col = Math.floor((s.t[k] - t0) / perPx);
    let kmin = k, kmax = k;
    let j = k + 1;
    while (j < n && s.t[j] <= t1 && Math.floor((s.t[j] - t0) / perPx) === col) {
      if (s.v[j] < s.v[kmin]) kmin = j;
      if (s.v[j] > s.v[kmax]) kmax = j;
      j++;
    }
    if (kmin === kmax) out.push(k); else if (kmin < kmax) out.push(kmin, kmax); else out.push(kmax, kmin);
    if (j - 1 !== kmin && j - 1 !== kmax && j - 1 !== k) out.push(j - 1);
    k = j;
  }
  if (k < n) out.push(k);  // one past the window: the line runs to the edge
  return out;
}

function drawChart(c, t0, t1) {
  const cv = c.canvas;
  const dpr = window.devicePixelRatio || 1;
  const w = cv.clientWidth, h = cv.clientHeight;
  if (cv.width !== Math.round(w * dpr) || cv.height !== Math.round(h * dpr)) {
    cv.width = Math.round(w * dpr); cv.height = Math.round(h * dpr);
  }
  const g = cv.getContext("2d");
  g.setTransform(dpr, 0, 0, dpr, 0, 0);
  g.clearRect(0, 0, w, h);
  const L = 52, R = 8, T = 6, B = 18;
  const pw = w - L - R, ph = h - T - B;
  const picks = c.lines.map((l) => {
    const s = view.series[l.name];
    return s ? { l, s, idx: visible(s, t0, t1, pw) } : null;
  }).filter((x) => x && x.idx.length);
  let ymin = Infinity, ymax = -Infinity;
  for (const p of picks) for (const k of p.idx) { ymin = Math.min(ymin, p.s.v[k]); ymax = Math.max(ymax, p.s.v[k]); }
  for (const hl of c.hlines) if (hl.include) { ymin = Math.min(ymin, hl.v); ymax = Math.max(ymax, hl.v); }
  if (!isFinite(ymin)) { ymin = 0; ymax = 1; }
  if (ymax - ymin < c.minSpan) { const m = (ymax + ymin) / 2; ymin = m - c.minSpan / 2; ymax = m + c.minSpan / 2; }
  const pad = (ymax - ymin) * 0.06; ymin -= pad; ymax += pad;
  const X = (t) => L + ((t - t0) / (t1 - t0)) * pw;
  const Y = (v) => T + (1 - (v - ymin) / (ymax - ymin)) * ph;
  // axes and grid
  g.strokeStyle = "#e3e8ed"; g.fillStyle = "#5b6773"; g.lineWidth = 1; g.font = "10px system-ui, sans-serif";
  const yStep = niceStep((ymax - ymin) / 4);
  for (let v = Math.ceil(ymin / yStep) * yStep; v <= ymax; v += yStep) {
    g.beginPath(); g.moveTo(L, Y(v)); g.lineTo(L + pw, Y(v)); g.stroke();
    g.textAlign = "right"; g.fillText(v.toFixed(decimals(yStep)), L - 4, Y(v) + 3);
  }
  const xStep = niceStep((t1 - t0) / 6);
  for (let t = Math.ceil(t0 / xStep) * xStep; t <= t1; t += xStep) {
    g.beginPath(); g.moveTo(X(t), T); g.lineTo(X(t), T + ph); g.stroke();
    g.textAlign = "center"; g.fillText(t.toFixed(decimals(xStep)) + " s", X(t), h - 5);
  }
  // event markers
  for (const e of view.events) {
    if (e.t < t0 || e.t > t1) continue;
    g.strokeStyle = e.unplanned ? "#b02a2a" : "#c08a00"; g.setLineDash([3, 3]);
    g.beginPath(); g.moveTo(X(e.t), T); g.lineTo(X(e.t), T + ph); g.stroke(); g.setLineDash([]);
  }
  // threshold lines
  for (const hl of c.hlines) {
    if (hl.v < ymin || hl.v > ymax) continue;
    g.strokeStyle = hl.color; g.setLineDash([6, 4]);
    g.beginPath(); g.moveTo(L, Y(hl.v)); g.lineTo(L + pw, Y(hl.v)); g.stroke(); g.setLineDash([]);
    g.fillStyle = hl.color; g.textAlign = "left"; g.fillText(hl.label, L + 4, Y(hl.v) - 3);
  }
  // series
  g.save(); g.beginPath(); g.rect(L, T, pw, ph); g.clip();
  for (const p of picks) {
    g.strokeStyle = p.l.color; g.lineWidth = p.l.width || 1.5; g.setLineDash(p.l.dash || []);
    g.beginPath();
    p.idx.forEach((k, i) => (i ? g.lineTo(X(p.s.t[k]), Y(p.s.v[k])) : g.moveTo(X(p.s.t[k]), Y(p.s.v[k]))));
    g.stroke(); g.setLineDash([]);
  }
  g.restore();
  if (view.cursorT !== null) {
    g.strokeStyle = "#000"; g.beginPath(); g.moveTo(X(view.cursorT), T); g.lineTo(X(view.cursorT), T + ph); g.stroke();
  }
  g.strokeStyle = "#9aa6b2"; g.strokeRect(L, T, pw, ph);
}

function niceStep(raw) {
  if (!(raw > 0)) return 1;
  const e = Math.pow(10, Math.floor(Math.log10(raw)));
  const f = raw / e;
  return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * e;
}
function decimals(step) { return Math.max(0, -Math.floor(Math.log10(step) + 1e-9)); }

let drawPending = false;
function redraw() {
  if (drawPending) return;
  drawPending = true;
  requestAnimationFrame(() => {
    drawPending = false;
    const now = view.cursorT !== null ? view.cursorT : view.simT;
    const win = Number($("window").value);
    const end = view.live ? Math.max(now, 1) : (win > 0 ? now : view.meta.duration_s);
    const t0 = win > 0 ? Math.max(0, end - win) : 0;
    const t1 = win > 0 ? Math.max(end, t0 + 1) : Math.max(end, 1);
    for (const c of charts) drawChart(c, t0, t1);
  });
}

// ---- page set-up from /api/meta ---------------------------------------------------------------

function setup(meta) {
  view.meta = meta;
  view.live = meta.live;
  document.title = `HPP view: ${meta.name}`;
  $("run-name").textContent = meta.name;
  $("run-mode").textContent = `${meta.mode}${meta.live ? "" : " (replay)"}`;
  $("sim-total").textContent = meta.duration_s.toFixed(0);
  const th = meta.thresholds;
  const fc = addChart("c-f", "lg-f", [{ name: "f", color: COLORS.f, label: "grid f" }], { minSpan: 0.05 });
  fc.hlines = [
    { v: meta.f_nominal_hz, color: "#888", label: `${meta.f_nominal_hz} Hz`, include: false },
    { v: th.fcr_deadband_hz, color: "#c08a00", label: `FCR deadband ${th.fcr_deadband_hz.toFixed(2)} Hz`, include: true },
    { v: th.ffr_hz, color: "#b02a2a", label: `FFR ${th.ffr_hz.toFixed(2)} Hz`, include: true },
    { v: th.fcr_full_hz, color: "#7a3db0", label: `FCR full ${th.fcr_full_hz.toFixed(2)} Hz`, include: false },
  ];
  addChart("c-hpp", "lg-hpp", [
    { name: "hpp_p", color: COLORS.p, label: "PoC power" },
    { name: "hpp_ref", color: COLORS.ref, label: "reference", dash: [5, 3], width: 2 },
  ]);
  addChart("c-hppest", "lg-hppest", [
    { name: "hpp_est", color: COLORS.est, label: "FROB estimate", width: 2 },
    { name: "hpp_truth", color: COLORS.truth, label: "sum of assets' P_d (truth)", width: 1.2 },
  ]);
  const holder = $("plant-charts");
  for (const p of meta.plants) {
    const k = p.key, up = k.toUpperCase();
    holder.insertAdjacentHTML("beforeend",
      `<div class="chart"><h3>${up} PoC power vs reference [MW] <span class="legend" id="lg-${k}"></span></h3><canvas id="c-${k}"></canvas></div>` +
      `<div class="chart"><h3>${up} FROB estimate vs ground truth [MW] <span class="legend" id="lg-${k}est"></span></h3><canvas id="c-${k}est"></canvas></div>`);
    addChart(`c-${k}`, `lg-${k}`, [
      { name: `${k}_p`, color: COLORS.p, label: "PoC power" },
      { name: `${k}_ref`, color: COLORS.ref, label: "reference", dash: [5, 3], width: 2 },
    ]);
    addChart(`c-${k}est`, `lg-${k}est`, [
      { name: `${k}_est`, color: COLORS.est, label: "FROB estimate", width: 2 },
      { name: `${k}_truth`, color: COLORS.truth, label: "sum of P_d (truth)", width: 1.2 },
    ]);
  }
  view.events = meta.events.map((e) => ({ ...e }));
  renderEvents();
  buildAssetTables(meta);
  $("window").addEventListener("change", redraw);
  window.addEventListener("resize", redraw);
}

function renderEvents() {
  const now = view.cursorT !== null ? view.cursorT : view.simT;
  $("events").innerHTML = view.events.map((e) =>
    `<li class="${e.t <= now ? "past" : ""}">${e.t.toFixed(2)} s: ${escapeHtml(e.text)}` +
    `${e.until !== undefined ? ` (until ${e.until.toFixed(2)} s)` : ""}</li>`).join("") || "<li>none</li>";
}

function escapeHtml(s) { return String(s).replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" })[c]); }

// ---- asset table ------------------------------------------------------------------------------

const TABLE_WIDTH_PX = 450;  // about one asset table's width: as many side by side as fit
const COLS = [["p", "P"], ["pa", "P avail"], ["up", "up"], ["dn", "down"], ["soc", "SOC %"], ["st", "status"],
              ["age", "age ms"], ["pd", "P_d"]];

// Every asset in one list (a title row per plant), cut into as many equal tables as fit side by
// side, so that a 120-asset plant takes about 40 rows of 15 px at 1600 px width.
function buildAssetTables(meta) {
  const box = $("asset-tables");
  box.innerHTML = "";
  const items = [];
  for (const p of meta.plants) {
    items.push({ plant: p.key, count: meta.assets.filter((a) => a.plant === p.key).length });
    for (const a of meta.assets) if (a.plant === p.key) items.push({ asset: a });
  }
  const columns = Math.max(1, Math.floor((box.clientWidth || 1200) / TABLE_WIDTH_PX));
  const perTable = Math.max(12, Math.ceil(items.length / columns));
  for (let i = 0; i < items.length; i += perTable) {
    const t = document.createElement("table");
    t.className = "assets-t";
    t.innerHTML = `<thead><tr><th>asset</th>${COLS.map((c) => `<th>${c[1]}</th>`).join("")}</tr></thead>`;
    const body = document.createElement("tbody");
    for (const it of items.slice(i, i + perTable)) {
      const tr = document.createElement("tr");
      if (it.plant) {
        tr.className = "plant-row";
        tr.innerHTML = `<td colspan="${COLS.length + 1}">${it.plant.toUpperCase()} (${it.count} assets)</td>`;
        body.appendChild(tr);
        continue;
      }
      const a = it.asset;
      tr.innerHTML = `<td title="id ${a.id}, ${a.rated_mw.toFixed(2)} MW rated">${a.name}</td>` +
        COLS.map((c) => `<td id="a-${a.id}-${c[0]}" data-col="${c[0]}">-</td>`).join("");
      body.appendChild(tr);
      const cells = {};
      for (const c of COLS) cells[c[0]] = tr.querySelector(`#a-${a.id}-${c[0]}`);
      view.assetCells[a.id] = cells;
    }
    t.appendChild(body);
    box.appendChild(t);
  }
  $("asset-note").textContent = `${meta.assets.length} assets; MW; headroom up = P avail - P, down = P - P min; ` +
    `age: simulated time since the asset's last measurement`;
}

// rows: [id, p, p_avail, up, down, soc|null, status, age_ms, p_d|null, malfunction, setpoint]
function renderAssets(rows) {
  const stale = 3 * 1000 * (view.meta.display_dt_s || 0.1) + 100;
  for (const r of rows) {
    const c = view.assetCells[r[0]];
    if (!c) continue;
    c.p.textContent = fmt(r[1], 3);
    c.pa.textContent = fmt(r[2], 3);
    c.up.textContent = fmt(r[3], 3);
    c.dn.textContent = fmt(r[4], 3);
    c.soc.textContent = r[5] === null ? "" : fmt(100 * r[5], 1);
    c.st.textContent = r[6] === null ? "-" : STATUS[r[6]] || String(r[6]);
    c.st.className = r[6] === null ? "" : `st-${r[6]}`;
    c.age.textContent = fmt(r[7], 0);
    c.age.className = r[7] !== null && r[7] > stale ? "stale" : "";
    c.pd.textContent = r[8] === null ? "" : fmt(r[8], 3);
    c.pd.className = r[9] ? "malf" : "";
  }
}

// ---- verdicts ---------------------------------------------------------------------------------

function renderVerdicts(s) {
  const rows = [];
  const pf = (ok) => `<span class="${ok ? "pass" : "fail"}">${ok ? "pass" : "FAIL"}</span>`;
  rows.push(["record complete", pf(s.complete === true) + (s.failure ? ` ${escapeHtml(s.failure)}` : "")]);
  if (s.lost_samples !== undefined) rows.push(["lost samples", s.lost_samples]);
  if (typeof s.nadir_hz === "number") rows.push(["nadir", `${s.nadir_hz.toFixed(4)} Hz at ${fmt(s.nadir_t_s, 2)} s`]);
  if (typeof s.rocof_max_hz_per_s === "number") rows.push(["RoCoF max", `${s.rocof_max_hz_per_s.toFixed(3)} Hz/s`]);
  if (s.rise_time_s !== undefined) rows.push(["rise time", s.rise_time_s === null ? "n/a" : `${s.rise_time_s.toFixed(2)} s`]);
  if (s.nordic && typeof s.nordic === "object") {
    if (s.nordic.pass !== undefined) rows.push(["Nordic checks", pf(s.nordic.pass)]);
    walkChecks(s.nordic, "", rows, pf);
  }
  if (s.stability && typeof s.stability === "object") {
    for (const [k, v] of Object.entries(s.stability)) {
      if (v && v.verdict) rows.push([`stability ${k}`, `<span class="${v.verdict === "stable" ? "pass" : "fail"}">${escapeHtml(v.verdict)}</span>`]);
    }
  }
  if (s.frob_rmse_mw && typeof s.frob_rmse_mw === "object") {
    rows.push(["FROB RMSE", Object.entries(s.frob_rmse_mw).map(([k, v]) => `${k} ${fmt(v, 4)}`).join(", ") + " MW"]);
  }
  if (typeof s.wall_time_s === "number") rows.push(["wall / RTF", `${s.wall_time_s.toFixed(1)} s / ${fmt(s.real_time_factor, 1)}x`]);
  $("verdicts").className = "";
  $("verdicts").innerHTML = `<table>${rows.map((r) => `<tr><td>${r[0]}</td><td>${r[1]}</td></tr>`).join("")}</table>`;
}

// Per link class (summary.json latency_ms, or the live table of the same shape): samples, one-way
// transport latency (wall receive - wall send), delivery latency (to the consuming tick) and the
// injected delay, all in ms.
function renderLinks(table) {
  const rows = Object.entries(table || {}).filter(([, v]) => v && v.count > 0);
  if (!rows.length) return;
  const f = (v) => (typeof v === "number" ? v.toFixed(v < 10 ? 2 : 1) : "-");
  const head = "<tr><th>link</th><th>n</th><th title=\"transport latency p50\">tr p50</th><th title=\"transport latency p99\">tr p99</th>" +
    "<th title=\"transport latency max\">tr max</th><th title=\"delivery latency p99 (to the consuming tick)\">dl p99</th>" +
    "<th title=\"mean injected delay\">inj</th></tr>";
  const body = rows.map(([k, v]) => `<tr data-link="${escapeHtml(k)}"><td>${escapeHtml(k)}</td><td>${v.count}</td>` +
    `<td>${f(v.transport_p50)}</td><td class="${v.transport_p99 > 2 ? "warn" : ""}">${f(v.transport_p99)}</td>` +
    `<td>${f(v.transport_max)}</td><td>${f(v.p99)}</td><td>${f(v.injected_mean)}</td></tr>`).join("");
  $("links").className = "";
  $("links").innerHTML = `<table>${head}${body}</table>`;
}

// Every object below `nordic` with a boolean "pass" is one check: ffr.ground_truth, fcr_d.poc, ...
// ("applicable": false is a check that could not be made: shown as n/a with its reason).
function walkChecks(o, path, rows, pf) {
  for (const [k, v] of Object.entries(o)) {
    if (!v || typeof v !== "object") continue;
    const p = Array.isArray(o) ? `${path}[${k}]` : path ? `${path}.${k}` : k;
    if (typeof v.pass === "boolean") {
      let text = v.applicable === false ? `<span class="muted">n/a</span>` : pf(v.pass);
      if (typeof v.measured === "number") text += ` ${fmt(v.measured, 3)}${v.limit !== null && v.limit !== undefined ? ` (limit ${v.limit})` : ""} ${v.unit || ""}`;
      if (v.note) text += ` <span class="muted">${escapeHtml(v.note)}</span>`;
      rows.push([`&nbsp;&nbsp;${p}`, text]);
    } else if (v.error) {
      rows.push([`&nbsp;&nbsp;${p}`, `<span class="fail">${escapeHtml(v.error)}</span>`]);
    }
    walkChecks(v, p, rows, pf);
  }
}

// ---- updates ----------------------------------------------------------------------------------

function apply(d) {
  if (d.reset) {
    view.series = {};
    view.events = view.meta.events.map((e) => ({ ...e }));
  }
  for (const [name, tv] of Object.entries(d.series || {})) {
    const s = seriesOf(name);
    for (let i = 0; i < tv[0].length; i++) { s.t.push(tv[0][i]); s.v.push(tv[1][i]); }
  }
  for (const m of d.markers || []) view.events.push({ t: m.t, text: m.text, unplanned: true });
  if (d.markers && d.markers.length) view.events.sort((a, b) => a.t - b.t);
  view.simT = d.t;
  view.updates++;
  const total = view.meta.duration_s;
  $("sim-t").textContent = d.t.toFixed(1);
  $("progress-bar").style.width = `${Math.min(100, (100 * d.t) / total).toFixed(1)}%`;
  $("rtf").textContent = d.rtf > 0 ? d.rtf.toFixed(1) : "-";
  $("wall").textContent = d.wall_s.toFixed(1);
  const f = view.series.f, p = view.series.hpp_p;
  $("f-now").textContent = f && f.v.length ? f.v[f.v.length - 1].toFixed(4) : "-";
  $("p-now").textContent = p && p.v.length ? p.v[p.v.length - 1].toFixed(3) : "-";
  if (view.cursorT === null && d.assets) renderAssets(d.assets);
  if (d.links) renderLinks(d.links);
  if (d.summary) {
    renderVerdicts(d.summary);
    renderLinks(d.summary.latency_ms);  // the final figures, also of a run without live ones
    view.finished = true;
  }
  renderEvents();
  redraw();
}

function setConn(text, cls) { const c = $("conn"); c.textContent = text; c.className = `badge ${cls}`; }

function startLive() {
  const es = new EventSource("/api/events");
  es.onopen = () => setConn("live", "ok");
  es.onmessage = (ev) => {
    const d = JSON.parse(ev.data);
    apply(d);
    if (d.closing || (view.finished && d.summary)) {
      es.close();
      setConn(view.finished ? "run ended" : "server closed", "idle");
    }
  };
  es.onerror = () => {
    if (view.finished) { es.close(); setConn("run ended", "idle"); } else setConn("reconnecting", "bad");
  };
}

async function startReplay() {
  setConn("replay", "ok");
  $("replay-controls").hidden = false;
  const d = await (await fetch("/api/state")).json();
  apply(d);
  const slider = $("slider");
  slider.max = String(view.meta.duration_s);
  slider.step = String(view.meta.display_dt_s || 0.1);
  view.cursorT = 0;
  let pending = null, inflight = false;
  const fetchAssets = async () => {
    if (inflight) return;
    inflight = true;
    while (pending !== null) {
      const t = pending; pending = null;
      try {
        const a = await (await fetch(`/api/assets?t=${t}`)).json();
        renderAssets(a.assets);
      } catch (e) { setConn("server gone", "bad"); }
    }
    inflight = false;
  };
  const seek = (t) => {
    view.cursorT = Math.max(0, Math.min(view.meta.duration_s, t));
    slider.value = String(view.cursorT);
    $("sim-t").textContent = view.cursorT.toFixed(1);
    const f = view.series.f;
    if (f && f.t.length) {
      let lo = 0, hi = f.t.length - 1;
      while (lo < hi) { const m = (lo + hi + 1) >> 1; if (f.t[m] <= view.cursorT) lo = m; else hi = m - 1; }
      $("f-now").textContent = f.v[lo].toFixed(4);
    }
    pending = view.cursorT;
    fetchAssets();
    renderEvents();
    redraw();
  };
  slider.addEventListener("input", () => seek(Number(slider.value)));
  let timer = null;
  $("play").addEventListener("click", () => {
    if (timer) { clearInterval(timer); timer = null; $("play").textContent = "play"; return; }
    $("play").textContent = "pause";
    let last = performance.now();
    timer = setInterval(() => {
      const now = performance.now();
      seek(view.cursorT + ((now - last) / 1000) * Number($("speed").value));
      last = now;
      if (view.cursorT >= view.meta.duration_s) $("play").click();
    }, 100);
  });
  seek(0);
}

(async function main() {
  try {
    const meta = await (await fetch("/api/meta")).json();
    setup(meta);
    if (meta.live) startLive(); else await startReplay();
  } catch (e) {
    setConn("error", "bad");
    throw e;
  }
})();
