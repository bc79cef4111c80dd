// truckride design explorer: the page over the JSON API (/api/...). Every change of a
// field asks the server for the linear answers and redraws; the time from the input to
// the redrawn page is shown in #latency (data-ms).
"use strict";

const CAB = ["cabin_mount_front", "cabin_mount_rear"];
const state = {
  preset: null,       // null: the truck's default
  scenario: null,     // null: as the scene says
  set: {},            // "NAME.FIELD" -> value (the overrides of the base design)
  scene: "bump-10kmh.toml",
  isoClass: "C",
  speed: 60,
  fields: [],         // from /api/fields
  base: null,         // base design's FRFs
  mapKey: "",
  seq: 0,
};

const $ = (id) => document.getElementById(id);

function query(extra = {}) {
  const q = new URLSearchParams();
  if (state.preset) q.append("preset", state.preset);
  if (state.scenario) q.append("scenario", state.scenario);
  for (const [k, v] of Object.entries(state.set)) q.append("set", `${k}=${v}`);
  for (const [k, v] of Object.entries(extra)) {
    if (Array.isArray(v)) v.forEach((x) => q.append(k, x)); else q.append(k, v);
  }
  return q.toString();
}

async function api(path, options) {
  const r = await fetch(path, options);
  const body = await r.json().catch(() => ({ error: `${r.status} ${r.statusText}` }));
  if (!r.ok) throw new Error(body.error || `${r.status}`);
  return body;
}

function showError(e) { $("error").textContent = e ? String(e.message || e) : ""; }
const fmt = (v, d = 4) => (v === null || v === undefined || Number.isNaN(v)) ? "–" : Number(v).toFixed(d);

// ---------------------------------------------------------------- charts
function axes(ctx, w, h, xr, yr, logx, xlabel, ylabel, title) {
  const m = { l: 66, r: 28, t: 22, b: 34 };
  const X = (x) => m.l + (w - m.l - m.r) * (logx ? (Math.log10(x) - Math.log10(xr[0])) / (Math.log10(xr[1]) - Math.log10(xr[0])) : (x - xr[0]) / (xr[1] - xr[0]));
  const Y = (y) => h - m.b - (h - m.t - m.b) * (y - yr[0]) / (yr[1] - yr[0]);
  ctx.clearRect(0, 0, w, h);
  ctx.fillStyle = "#fff"; ctx.fillRect(0, 0, w, h);
  ctx.strokeStyle = "#999"; ctx.lineWidth = 1;
  ctx.strokeRect(m.l, m.t, w - m.l - m.r, h - m.t - m.b);
  ctx.fillStyle = "#333"; ctx.font = "12px sans-serif";
  ctx.fillText(title, m.l, 14);
  ctx.fillText(xlabel, w / 2 - 30, h - 4);
  ctx.save(); ctx.translate(11, h / 2 + 30); ctx.rotate(-Math.PI / 2); ctx.fillText(ylabel, 0, 0); ctx.restore();
  const ticks = logx ? [0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50].filter((t) => t >= xr[0] && t <= xr[1])
    : Array.from({ length: 6 }, (_, i) => xr[0] + (xr[1] - xr[0]) * i / 5);
  ticks.forEach((t) => ctx.fillText(+t.toPrecision(3), X(t) - 8, h - m.b + 14));
  for (let i = 0; i <= 4; i++) {
    const v = yr[0] + (yr[1] - yr[0]) * i / 4;
    ctx.fillText(+v.toPrecision(3), 16, Y(v) + 4);
  }
  return { X, Y, m };
}

function lines(canvas, series, { logx = false, xlabel = "", ylabel = "", title = "" } = {}) {
  const ctx = canvas.getContext("2d");
  const xs = series.flatMap((s) => s.x).filter((v) => Number.isFinite(v) && (!logx || v > 0));
  const ys = series.flatMap((s) => s.y).filter(Number.isFinite);
  if (!xs.length || !ys.length) return;
  let yr = [Math.min(0, ...ys), Math.max(...ys)];
  if (yr[1] === yr[0]) yr[1] = yr[0] + 1;
  const { X, Y } = axes(ctx, canvas.width, canvas.height, [Math.min(...xs), Math.max(...xs)], yr, logx, xlabel, ylabel, title);
  series.forEach((s, i) => {
    ctx.strokeStyle = s.color; ctx.lineWidth = s.dashed ? 1.5 : 2;
    ctx.setLineDash(s.dashed ? [6, 4] : []);
    ctx.beginPath();
    s.x.forEach((x, j) => { const p = [X(x), Y(s.y[j])]; j ? ctx.lineTo(...p) : ctx.moveTo(...p); });
    ctx.stroke();
    ctx.setLineDash([]);
    ctx.fillStyle = s.color; ctx.fillText(s.label, canvas.width - 230, 36 + 15 * i);
  });
}

// ---------------------------------------------------------------- the live panel
function fieldValue(key) {
  if (key in state.set) return state.set[key];
  const f = state.fields.find((x) => x.key === key);
  return f ? f.base : null;
}

function renderFields() {
  const body = $("fields").querySelector("tbody");
  body.innerHTML = "";
  for (const f of state.fields) {
    const id = "field-" + f.key.replace(".", "-");
    const tr = document.createElement("tr");
    if (f.key in state.set) tr.className = "changed";
    tr.innerHTML = `<td>${f.label}</td><td><input id="${id}" type="number" step="any" min="0"></td><td>${f.unit}</td><td class="base">${+f.base.toPrecision(6)}</td><td><button title="back to the base value">reset</button></td>`;
    const input = tr.querySelector("input");
    input.value = fieldValue(f.key);
    input.addEventListener("change", () => {
      const v = Number(input.value);
      if (input.value === "" || !Number.isFinite(v)) { showError(`${f.label}: not a number`); return; }
      if (v === f.base) delete state.set[f.key]; else state.set[f.key] = v;
      tr.className = f.key in state.set ? "changed" : "";
      update();
    });
    tr.querySelector("button").addEventListener("click", () => { delete state.set[f.key]; renderFields(); update(); });
    body.appendChild(tr);
  }
}

async function loadFields() {
  const r = await api("/api/fields?" + query());
  state.fields = r.fields;
  state.rattle = r.rattle_space_m;
  renderFields();
  document.querySelectorAll("#scenarios button").forEach((b) => b.classList.toggle("active", Number(b.dataset.n) === r.scenario));
}

function frfQuery(output, withSet) {
  const saved = state.set;
  if (!withSet) state.set = {};
  const q = query({ input: "both", output, quantity: "displacement", fmin: 0.1, fmax: 20, points: 300, speed_kmh: state.speed });
  state.set = saved;
  return q;
}

async function baseFrfs() {
  const [seat, axle] = await Promise.all([
    api("/api/frf?" + frfQuery("seat", false)), api("/api/frf?" + frfQuery("front_axle", false))]);
  state.base = { seat, axle };
}

function drawFrfs(seat, axle) {
  const b = state.base;
  lines($("frf"), [
    { x: seat.frequency_hz, y: seat.magnitude, color: "#1f77b4", label: "seat / road, design" },
    ...(b ? [{ x: b.seat.frequency_hz, y: b.seat.magnitude, color: "#1f77b4", dashed: true, label: "base" }] : []),
  ], { logx: true, xlabel: "frequency, Hz", ylabel: "m/m", title: `seat displacement per road displacement (both axles, ${state.speed} km/h)` });
  const ratio = (s, a) => s.magnitude.map((m, i) => m / a.magnitude[i]);
  lines($("transmissibility"), [
    { x: seat.frequency_hz, y: ratio(seat, axle), color: "#d62728", label: "seat / front axle, design" },
    ...(b ? [{ x: b.seat.frequency_hz, y: ratio(b.seat, b.axle), color: "#d62728", dashed: true, label: "base" }] : []),
  ], { logx: true, xlabel: "frequency, Hz", ylabel: "m/m", title: "seat / axle transmissibility" });
  $("frf").dataset.hash = String(seat.magnitude.reduce((a, v) => a + v, 0));
}

function drawModes(m) {
  const seat = $("seat-hz");
  seat.textContent = m.seat_damped_hz === null ? "none (no lightly damped seat mode)" : fmt(m.seat_damped_hz);
  seat.dataset.value = m.seat_damped_hz === null ? "" : String(m.seat_damped_hz);
  const body = $("modes").querySelector("tbody");
  // A mode that does not oscillate has no damped frequency: it is overdamped, with a time
  // constant.
  const numbers = (x) => x.overdamped
    ? `<td colspan="2" class="overdamped">overdamped, τ = ${fmt(x.time_constant_s, 4)} s</td>`
    : `<td>${fmt(x.damped_hz)}</td><td>${fmt(x.damping_ratio, 3)}</td>`;
  body.innerHTML = m.modes.map((x, i) => `<tr${i === m.seat_mode ? ' class="changed"' : ""}><td>${i + 1}</td>${numbers(x)}<td>${fmt(x.seat_energy_fraction, 3)}</td></tr>`).join("");
}

function drawComfort(c) {
  const t = c.time_domain, f = c.frequency_domain;
  $("scene-name").textContent = c.scene;
  $("aw-scene").textContent = fmt(t.a_w_m_s2);
  $("aw-scene").dataset.value = t.a_w_m_s2 ?? "";
  $("vdv-scene").textContent = fmt(t.vdv_m_s1_75);
  $("mtvv-scene").textContent = fmt(t.mtvv_m_s2);
  $("band-scene").textContent = t.comfort || t.note || "–";
  $("iso-name").textContent = f.road;
  $("aw-iso").textContent = fmt(f.a_w_m_s2);
  $("aw-iso").dataset.value = f.a_w_m_s2;
  $("band-iso").textContent = f.comfort;
  $("travel").textContent = `${fmt(t.cab_mount_travel_m * 1e3, 1)} mm on the scene, ${fmt(f.cab_mount_travel_m * 1e3, 1)} mm (3σ) on the ISO road, against a rattle space of ${fmt(c.rattle_space_m * 1e3, 1)} mm`;
  $("constraints").innerHTML = c.constraints.map((k) => `<li class="${k.met ? "met" : "unmet"}">${k.name}: ${fmt(k.value, 4)} ${k.bound} ${fmt(k.limit, 4)}</li>`).join("");
}

async function update() {
  const seq = ++state.seq;
  const t0 = performance.now();
  $("status").textContent = "computing…";
  try {
    const [modes, seat, axle, comfort] = await Promise.all([
      api("/api/modes?" + query()),
      api("/api/frf?" + frfQuery("seat", true)),
      api("/api/frf?" + frfQuery("front_axle", true)),
      api("/api/comfort?" + query({ scene: state.scene, class: state.isoClass, speed_kmh: state.speed })),
    ]);
    if (seq !== state.seq) return;
    drawModes(modes); drawFrfs(seat, axle); drawComfort(comfort);
    $("set-options").textContent = Object.entries(state.set).map(([k, v]) => `--set ${k}=${v}`).join(" ") || "(the base design)";
    showError(null);
    const ms = performance.now() - t0;
    $("latency").textContent = `live panel redrawn in ${ms.toFixed(0)} ms`;
    $("latency").dataset.ms = ms.toFixed(1);
    $("status").textContent = "ready";
    drawMap();
  } catch (e) {
    if (seq === state.seq) { showError(e); $("status").textContent = "error"; }
  }
}

// ---------------------------------------------------------------- the design map
function mapQuery() {
  const others = Object.fromEntries(Object.entries(state.set).filter(([k]) => !CAB.some((c) => k.startsWith(c + "."))));
  const saved = state.set; state.set = others;
  const q = query({ scene: state.scene, class: state.isoClass, speed_kmh: state.speed, k: "20000:200000:40", c: "500:10000:40" });
  state.set = saved;
  return q;
}

async function drawMap() {
  const q = mapQuery();
  if (q !== state.mapKey) {
    const t0 = performance.now();
    state.map = await api("/api/map?" + q);
    state.mapKey = q;
    paintMap();
    const ms = performance.now() - t0;
    $("map-latency").textContent = `(map of ${state.map.grid.length} designs in ${ms.toFixed(0)} ms)`;
    $("map-latency").dataset.ms = ms.toFixed(1);
  } else paintMap();
}

function paintMap() {
  const r = state.map; if (!r) return;
  const cv = $("map"), ctx = cv.getContext("2d");
  const ks = r.k_values, cs = r.c_values;
  const vals = r.grid.map((p) => p.a_w_m_s2).filter(Number.isFinite);
  const lo = Math.min(...vals), hi = Math.max(...vals);
  const { X, Y, m } = axes(ctx, cv.width, cv.height, [cs[0], cs[cs.length - 1]], [ks[0], ks[ks.length - 1]], false, "cab-mount damping per mount, N s/m", "rate, N/m", `seat a_w, ${lo.toFixed(3)} (blue) to ${hi.toFixed(3)} m/s² (yellow); grey: constraints not met`);
  const dc = (cs[1] - cs[0]) || 1, dk = (ks[1] - ks[0]) || 1;
  r.grid.forEach((p) => {
    const u = (p.a_w_m_s2 - lo) / ((hi - lo) || 1);
    ctx.fillStyle = p.feasible ? `hsl(${240 - 180 * u}, 70%, ${35 + 25 * u}%)` : `hsl(0, 0%, ${70 + 20 * u}%)`;
    const x0 = X(p.c - dc / 2), x1 = X(p.c + dc / 2), y0 = Y(p.k + dk / 2), y1 = Y(p.k - dk / 2);
    ctx.fillRect(x0, y0, x1 - x0 + 0.5, y1 - y0 + 0.5);
  });
  const k = fieldValue("cabin_mount_front.k"), c = fieldValue("cabin_mount_front.c");
  ctx.strokeStyle = "#000"; ctx.lineWidth = 2;
  ctx.beginPath(); ctx.arc(X(c), Y(k), 6, 0, 2 * Math.PI); ctx.stroke();
  // Each constraint's boundary: the cell edges between designs that meet it and designs
  // that do not (travel red, seat frequency white).
  const holds = [
    { color: "#d62728", label: "travel", ok: (p) => !(p.violations || []).some((v) => v.includes("travel")) },
    { color: "#ffffff", label: "seat frequency", ok: (p) => !(p.violations || []).some((v) => v.includes("seat")) },
  ];
  const at = (i, j) => r.grid[i * cs.length + j];
  ctx.lineWidth = 2;
  holds.forEach((h, n) => {
    ctx.strokeStyle = h.color;
    ctx.beginPath();
    for (let i = 0; i < ks.length; i++) {
      for (let j = 0; j < cs.length; j++) {
        const here = h.ok(at(i, j));
        if (j + 1 < cs.length && here !== h.ok(at(i, j + 1))) {
          const x = X(cs[j] + dc / 2);
          ctx.moveTo(x, Y(ks[i] - dk / 2)); ctx.lineTo(x, Y(ks[i] + dk / 2));
        }
        if (i + 1 < ks.length && here !== h.ok(at(i + 1, j))) {
          const y = Y(ks[i] + dk / 2);
          ctx.moveTo(X(cs[j] - dc / 2), y); ctx.lineTo(X(cs[j] + dc / 2), y);
        }
      }
    }
    ctx.stroke();
    ctx.fillStyle = h.color === "#ffffff" ? "#555" : h.color;
    ctx.fillText(`— ${h.label} limit`, cv.width - 150, 40 + 14 * n);
  });
  if (r.optimum) { ctx.fillStyle = "#fff"; ctx.fillRect(X(r.optimum.c) - 3, Y(r.optimum.k) - 3, 6, 6); }
  cv.onclick = (ev) => {
    const b = cv.getBoundingClientRect();
    const px = (ev.clientX - b.left) * cv.width / b.width, py = (ev.clientY - b.top) * cv.height / b.height;
    const cc = cs[0] + (cs[cs.length - 1] - cs[0]) * (px - m.l) / (cv.width - m.l - m.r);
    const kk = ks[ks.length - 1] - (ks[ks.length - 1] - ks[0]) * (py - m.t) / (cv.height - m.t - m.b);
    const near = (arr, v) => arr.reduce((a, x) => Math.abs(x - v) < Math.abs(a - v) ? x : a, arr[0]);
    const kv = +near(ks, kk).toPrecision(6), cvv = +near(cs, cc).toPrecision(6);
    for (const g of CAB) { state.set[g + ".k"] = kv; state.set[g + ".c"] = cvv; }
    renderFields(); update();
  };
}

// ---------------------------------------------------------------- 3D runs
async function run3d() {
  const status = $("run-status");
  status.textContent = "starting"; status.dataset.state = "queued";
  $("rrd-link").hidden = true; $("rrd-open").hidden = true;
  try {
    let job = await api("/api/run3d?" + query({ scene: state.scene }), { method: "POST" });
    while (job.state === "queued" || job.state === "running") {
      status.textContent = job.stage; status.dataset.state = job.state;
      $("run-progress").value = job.progress;
      await new Promise((r) => setTimeout(r, 300));
      job = await api(`/api/jobs/${job.id}`);
    }
    $("run-progress").value = job.progress;
    status.dataset.state = job.state;
    if (job.state === "failed") { status.textContent = "failed: " + job.error; return; }
    status.textContent = "done";
    const s = job.seat;
    lines($("run-seat"), [
      { x: s.time_s, y: s.linear, color: "#1f77b4", label: "7-DOF half truck" },
      { x: s.time_s, y: s.multibody, color: "#ff7f0e", label: "3D multibody truck" },
    ], { xlabel: "time, s", ylabel: "m/s²", title: "seat vertical acceleration, both models" });
    const rows = Object.entries(job.summary.models).map(([name, m]) => `<tr><td>${name}</td><td>${fmt(m.seat.rms_m_s2)}</td><td>${fmt(m.seat.a_w_m_s2)}</td><td>${fmt(m.seat.vdv_m_s1_75)}</td><td>${fmt(m.seat.mtvv_m_s2)}</td></tr>`).join("");
    $("run-summary").innerHTML = `<tr><th>model</th><th>seat r.m.s. m/s²</th><th>a<sub>w</sub></th><th>VDV</th><th>MTVV</th></tr>${rows}`;
    const link = $("rrd-link"); link.href = job.rrd; link.download = `truckride-design-${job.id}.rrd`; link.hidden = false;
    if (state.rerun) { const o = $("rrd-open"); o.hidden = false; o.onclick = () => api(`/api/jobs/${job.id}/open`, { method: "POST" }).catch(showError); }
  } catch (e) { status.textContent = "failed"; status.dataset.state = "failed"; showError(e); }
}

// ---------------------------------------------------------------- export and load
async function exportScene() {
  try {
    const r = await api("/api/export?" + query({ scene: state.scene }));
    const a = document.createElement("a");
    a.href = URL.createObjectURL(new Blob([r.scene_toml], { type: "application/toml" }));
    a.download = r.file_name; a.click();
    $("set-options").textContent = r.set_options || "(the base design)";
  } catch (e) { showError(e); }
}

async function loadScene(file) {
  try {
    const r = await api("/api/load", { method: "POST", body: await file.text() });
    state.preset = r.preset; state.scenario = r.scenario; state.set = {};
    for (const s of r.set) { const [k, v] = s.split("="); state.set[k] = Number(v); }
    if (state.preset) $("preset").value = state.preset;
    await loadFields(); await baseFrfs(); update();
  } catch (e) { showError(e); }
}

// ---------------------------------------------------------------- start
async function start() {
  try {
    const info = await api("/api/info");
    state.rerun = info.rerun;
    const sc = $("scene");
    sc.innerHTML = info.scenes.map((s) => `<option value="${s.name}" title="${s.description}">${s.name}</option>`).join("");
    if (!info.scenes.some((s) => s.name === state.scene)) state.scene = info.scenes[0].name;
    sc.value = state.scene;
    sc.onchange = () => { state.scene = sc.value; update(); };
    $("iso-class").innerHTML = "ABCDEFGH".split("").map((c) => `<option>${c}</option>`).join("");
    $("iso-class").value = state.isoClass;
    $("iso-class").onchange = () => { state.isoClass = $("iso-class").value; update(); };
    $("iso-speed").onchange = async () => { state.speed = Number($("iso-speed").value); await baseFrfs(); update(); };
    const f = await api("/api/fields");
    $("preset").innerHTML = f.presets.map((p) => `<option>${p}</option>`).join("");
    $("preset").value = f.preset;
    $("preset").onchange = async () => { state.preset = $("preset").value; await loadFields(); await baseFrfs(); update(); };
    const bar = $("scenarios");
    for (const n of f.scenarios) {
      const b = document.createElement("button");
      b.id = `scenario-${n}`; b.textContent = n; b.dataset.n = n;
      b.onclick = async () => {
        state.scenario = n;
        for (const k of Object.keys(state.set)) if (CAB.some((c) => k.startsWith(c + "."))) delete state.set[k];
        await loadFields(); await baseFrfs(); update();
      };
      bar.appendChild(b);
    }
    $("reset-all").onclick = () => { state.set = {}; renderFields(); update(); };
    $("run3d").onclick = run3d;
    $("export-scene").onclick = exportScene;
    $("load-scene").onchange = (e) => e.target.files[0] && loadScene(e.target.files[0]);
    await loadFields();
    await baseFrfs();
    await update();
  } catch (e) { showError(e); $("status").textContent = "error"; }
}
start();
