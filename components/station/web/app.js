// PERAL station page: live state over server-sent events (/api/events: "state" and "map"
// events), drawn on canvases. window.peral holds what the page shows, for tests and debugging.
"use strict";
const peral = (window.peral = { connected: false, updates: 0, mapUpdates: 0, state: null, map: null, drawn: 0 });
const $ = (id) => document.getElementById(id);
const fmt = (x, d = 2) => (x === null || x === undefined || Number.isNaN(x) ? "–" : Number(x).toFixed(d));
const esc = (s) => String(s).replace(/[&<>"']/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "'": "&#39;" })[c]);

// Turbo-like colour ramp, t in [0,1].
const RAMP = [[48, 18, 59], [70, 134, 251], [26, 228, 182], [162, 252, 60], [250, 186, 57], [228, 70, 10], [122, 4, 3]];
function ramp(t) {
  t = Math.min(1, Math.max(0, t)) * (RAMP.length - 1);
  const i = Math.min(RAMP.length - 2, Math.floor(t)), f = t - i, a = RAMP[i], b = RAMP[i + 1];
  return [0, 1, 2].map((k) => Math.round(a[k] + (b[k] - a[k]) * f));
}

let mapImage = null; // offscreen canvas of the height grid
function decodeMap(m) {
  if (!m || !m.width || !m.height) return null;
  const raw = atob(m.cells), c = document.createElement("canvas");
  c.width = m.width; c.height = m.height;
  const ctx = c.getContext("2d"), img = ctx.createImageData(m.width, m.height);
  for (let y = 0; y < m.height; y++)
    for (let x = 0; x < m.width; x++) {
      const v = raw.charCodeAt(y * m.width + x), o = ((m.height - 1 - y) * m.width + x) * 4; // y up
      if (!v) continue;
      const [r, g, b] = ramp((v - 1) / 254);
      img.data[o] = r; img.data[o + 1] = g; img.data[o + 2] = b; img.data[o + 3] = 255;
    }
  ctx.putImageData(img, 0, 0);
  return c;
}

// World bounds of everything worth showing, then a y-up transform that fits the canvas.
function view(canvas) {
  const s = peral.state || {}, pts = [];
  const m = peral.map;
  if (m && m.width) pts.push([m.x0, m.y0], [m.x0 + m.width * m.resolution, m.y0 + m.height * m.resolution]);
  for (const p of s.trail || []) pts.push(p);
  for (const p of (s.reference && s.reference.points) || []) pts.push(p);
  if (s.pose) pts.push([s.pose.x, s.pose.y]);
  if (!pts.length) pts.push([-5, -5], [5, 5]);
  let [x0, y0, x1, y1] = [Infinity, Infinity, -Infinity, -Infinity];
  for (const [x, y] of pts) { x0 = Math.min(x0, x); y0 = Math.min(y0, y); x1 = Math.max(x1, x); y1 = Math.max(y1, y); }
  const pad = 0.5; x0 -= pad; y0 -= pad; x1 += pad; y1 += pad;
  const k = Math.min(canvas.width / (x1 - x0), canvas.height / (y1 - y0));
  const ox = (canvas.width - k * (x1 - x0)) / 2, oy = (canvas.height - k * (y1 - y0)) / 2;
  return { k, px: (x) => ox + (x - x0) * k, py: (y) => canvas.height - oy - (y - y0) * k };
}

function line(ctx, v, pts, style, width, dash) {
  if (!pts || pts.length < 2) return;
  ctx.save(); ctx.strokeStyle = style; ctx.lineWidth = width; ctx.setLineDash(dash || []);
  ctx.beginPath(); pts.forEach(([x, y], i) => (i ? ctx.lineTo(v.px(x), v.py(y)) : ctx.moveTo(v.px(x), v.py(y)))); ctx.stroke();
  ctx.restore();
}

function drawMap() {
  const canvas = $("map"), ctx = canvas.getContext("2d"), s = peral.state || {};
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  const v = view(canvas), m = peral.map;
  if (mapImage && m) {
    ctx.imageSmoothingEnabled = false;
    ctx.drawImage(mapImage, v.px(m.x0), v.py(m.y0 + m.height * m.resolution), m.width * m.resolution * v.k, m.height * m.resolution * v.k);
  }
  line(ctx, v, s.reference && s.reference.points, "#8fa3ff", 1.5, [6, 4]);
  line(ctx, v, s.plan, "#ffd24a", 2);
  line(ctx, v, s.trail, "#ff6ad5", 2);
  for (const t of s.targets || []) {
    const r = Math.max(6, (t.length / 2) * v.k);
    ctx.save(); ctx.lineWidth = 2;
    ctx.strokeStyle = t.retracted || t.dropped ? "#778" : t.confirmed ? "#ff3b3b" : "#e6d36a";
    ctx.setLineDash(t.confirmed && !t.retracted ? [] : [3, 3]);
    ctx.beginPath(); ctx.arc(v.px(t.x), v.py(t.y), r, 0, 2 * Math.PI); ctx.stroke();
    ctx.fillStyle = ctx.strokeStyle; ctx.font = "12px sans-serif";
    ctx.fillText(`#${t.id} ${(t.confidence * 100).toFixed(0)}%`, v.px(t.x) + r + 3, v.py(t.y) - 3);
    ctx.restore();
  }
  if (s.pose) {
    const { x, y, yaw } = s.pose, L = Math.max(10, 0.3 * v.k);
    ctx.save(); ctx.translate(v.px(x), v.py(y)); ctx.rotate(-yaw);
    ctx.fillStyle = s.pose.stale ? "#777" : "#fff";
    ctx.beginPath(); ctx.moveTo(L, 0); ctx.lineTo(-L * 0.6, L * 0.5); ctx.lineTo(-L * 0.6, -L * 0.5); ctx.closePath(); ctx.fill();
    ctx.restore();
  }
  peral.drawn++;
}

function drawChart() {
  const c = $("chart"), ctx = c.getContext("2d"), s = peral.state;
  ctx.clearRect(0, 0, c.width, c.height);
  const h = (s && s.completeness && s.completeness.history) || [];
  if (h.length < 2) return;
  const hasRef = h.some((p) => p[1] >= 0);
  const val = (p) => (hasRef ? p[1] : p[3]);
  const t0 = h[0][0], t1 = h[h.length - 1][0] || t0 + 1, vmax = hasRef ? 1 : Math.max(1, ...h.map(val));
  ctx.strokeStyle = "#333"; ctx.strokeRect(0, 0, c.width, c.height);
  ctx.strokeStyle = "#1ae4b6"; ctx.lineWidth = 2; ctx.beginPath();
  h.forEach((p, i) => {
    const x = ((p[0] - t0) / Math.max(1e-6, t1 - t0)) * (c.width - 4) + 2, y = c.height - 2 - (Math.max(0, val(p)) / vmax) * (c.height - 4);
    i ? ctx.lineTo(x, y) : ctx.moveTo(x, y);
  });
  ctx.stroke();
  const last = h[h.length - 1];
  $("compl").textContent = hasRef
    ? `completeness ${fmt(last[1] * 100, 1)}% (near ground ${fmt(last[2] * 100, 1)}%) at t=${fmt(last[0], 1)} s`
    : `no reference map: ${last[3]} occupied voxels at t=${fmt(last[0], 1)} s`;
}

function rows(id, items, render) {
  $(id).querySelector("tbody").innerHTML = items.map(render).join("");
}

function render() {
  const s = peral.state;
  if (!s) return;
  const robot = $("robot");
  if (s.pose) {
    robot.textContent = `pose (${fmt(s.pose.x)}, ${fmt(s.pose.y)}) m, yaw ${fmt((s.pose.yaw * 180) / Math.PI, 0)}°, t=${fmt(s.pose.robot_time, 1)} s` + (s.pose.stale ? " — STALE" : "");
    robot.className = "badge " + (s.pose.stale ? "bad" : "ok");
  }
  const e = s.excitation;
  $("exc").textContent = e ? `excitation: ${["off", "fixed", "adaptive"][e.mode] || e.mode}, amp ${fmt(e.amplitude)} m/s, pitch ${fmt((e.predicted_pitch * 180) / Math.PI, 1)}°` + (e.stale ? " (stale)" : "") : "excitation: –";
  $("exc").className = "badge " + (e && !e.stale ? "ok" : "");
  rows("targets", s.targets, (t) => {
    const state = t.retracted ? "retracted" : t.dropped ? "not seen lately" : t.confirmed ? "confirmed" : "candidate";
    const cls = t.retracted ? "retracted" : t.confirmed ? "" : "candidate";
    return `<tr class="${cls}"><td>${t.id}</td><td>${fmt(t.x)}, ${fmt(t.y)}</td><td>${fmt(t.confidence * 100, 0)}%</td><td>${fmt(t.first_seen, 1)}</td><td>${state}</td></tr>`;
  });
  rows("health", s.health, (h) => `<tr class="${h.stale ? "stale" : ""}"><td>${esc(h.component)}</td><td>${["OK", "WARN", "ERROR"][h.level] || h.level}</td><td>${fmt(h.age, 1)}</td><td class="text">${esc(h.text)}</td></tr>`);
  rows("topics", s.topics, (t) => `<tr class="${t.stale ? "stale" : ""}"><td>${esc(t.topic)}${t.latched ? " (latched)" : ""}${t.stale ? " — stale" : ""}</td><td>${fmt(t.rate, 1)}</td><td>${fmt(t.age, 1)}</td></tr>`);
  if (s.info && s.info.teleop === "on") $("teleop").hidden = false;
  drawMap();
  drawChart();
}

function connect() {
  const es = new EventSource("/api/events");
  es.onopen = () => { peral.connected = true; $("link").textContent = "live"; $("link").className = "badge ok"; };
  es.onerror = () => { peral.connected = false; $("link").textContent = "reconnecting…"; $("link").className = "badge bad"; };
  es.addEventListener("state", (ev) => { peral.state = JSON.parse(ev.data); peral.updates++; render(); });
  es.addEventListener("map", (ev) => {
    peral.map = JSON.parse(ev.data); peral.mapUpdates++; mapImage = decodeMap(peral.map);
    $("mapinfo").textContent = peral.map.width ? `${peral.map.occupied} occupied voxels, ${fmt(peral.map.resolution)} m cells` : "empty map";
    $("zrange").textContent = `${fmt(peral.map.z_min, 1)} … ${fmt(peral.map.z_max, 1)} m`;
    render();
  });
}

// Teleop: hold a key or button; the command repeats every 100 ms while held, stops on release.
let held = null;
function sendTeleop(v, w) {
  const s = peral.state, lim = { v: 0.3, w: 1.0 };
  fetch(`/api/teleop?v=${(v * lim.v).toFixed(3)}&w=${(w * lim.w).toFixed(3)}`, { method: "POST" })
    .then((r) => ($("teleopstate").textContent = r.ok ? `v=${fmt(v * lim.v)} w=${fmt(w * lim.w)}` : `refused (${r.status})`))
    .catch(() => ($("teleopstate").textContent = "no station"));
  return s;
}
setInterval(() => held && sendTeleop(held[0], held[1]), 100);
const KEYS = { ArrowUp: [1, 0], ArrowDown: [-1, 0], ArrowLeft: [0, 1], ArrowRight: [0, -1] };
document.addEventListener("keydown", (e) => { if (KEYS[e.key] && !$("teleop").hidden) { held = KEYS[e.key]; e.preventDefault(); } });
document.addEventListener("keyup", (e) => { if (KEYS[e.key]) { held = null; sendTeleop(0, 0); } });
document.querySelectorAll(".pad button").forEach((b) => {
  const go = () => (held = [Number(b.dataset.v), Number(b.dataset.w)]);
  const halt = () => { held = null; sendTeleop(0, 0); };
  b.addEventListener("mousedown", go); b.addEventListener("mouseup", halt); b.addEventListener("mouseleave", () => held && halt());
});

connect();
setInterval(render, 1000); // ages keep counting even when nothing arrives
