// panomap serve's view picker (issue 41). It uses only the HTTP interface the README documents:
// /preview.png, /view.json, /overview.png, /scene.toml and /render.
"use strict";

const $ = (id) => document.getElementById(id);
const preview = $("preview"), statusLine = $("status"), overview = $("overview");
const controls = $("controls"), undoButton = $("undo"), saveLink = $("save");

// The view: the keys the user has set (the others stay automatic), the style and the names.
let view = { keys: {}, style: "berann", labels: true };
const history = [];
let facts = null;  // the server's /view.json for the view shown: camera, light, footprint
const overviewImage = new Image();

function query(v, extra) {
  const p = new URLSearchParams();
  for (const [k, val] of Object.entries(v.keys)) p.set(k, String(val));
  p.set("style", v.style);
  p.set("labels", v.labels ? "on" : "off");
  for (const [k, val] of Object.entries(extra || {})) p.set(k, val);
  return p.toString();
}

function previewSize() {
  const box = $("stage").getBoundingClientRect();
  // 960x540 unless the window is smaller; the aspect of the render is the user's choice later.
  const w = Math.max(320, Math.min(960, Math.floor(box.width - 16)));
  return { w, h: Math.round((w * 9) / 16) };
}

// Two kinds of request: a coarse frame while dragging (base shading, half size), then the full
// preview once the mouse rests. A newer request aborts the older one here, and the server
// cancels its painting too.
let inflight = null, fullTimer = null, coarseBusy = false, coarsePending = false;

async function fetchPicture(depth) {
  const { w, h } = previewSize();
  const size = depth === "base" ? `${Math.round(w / 2)}x${Math.round(h / 2)}` : `${w}x${h}`;
  if (inflight) inflight.abort();
  const ctl = new AbortController();
  inflight = ctl;
  const t0 = performance.now();
  try {
    const r = await fetch(`preview.png?${query(view, { size, depth })}`, { signal: ctl.signal });
    if (r.status === 409) return;  // superseded by a newer preview
    if (!r.ok) throw new Error(await r.text());
    const blob = await r.blob();
    const old = preview.src;
    preview.src = URL.createObjectURL(blob);
    preview.dataset.depth = depth;
    preview.dataset.size = size;
    if (old.startsWith("blob:")) URL.revokeObjectURL(old);
    if (depth === "full") {
      preview.dataset.painted = String(Number(preview.dataset.painted || 0) + 1);
      showStatus(`painted ${size} in ${((performance.now() - t0) / 1000).toFixed(2)} s`);
    }
  } catch (e) {
    if (e.name !== "AbortError") showStatus(e.message.trim(), true);
  } finally {
    if (inflight === ctl) inflight = null;
  }
}

async function coarse() {
  if (coarseBusy) { coarsePending = true; return; }
  coarseBusy = true;
  await fetchPicture("base");
  coarseBusy = false;
  if (coarsePending) { coarsePending = false; coarse(); }
}

function refresh(dragging) {
  clearTimeout(fullTimer);
  if (dragging) coarse();
  fullTimer = setTimeout(() => { fetchPicture("full"); fetchFacts(); }, dragging ? 250 : 0);
  saveLink.href = `scene.toml?${query(view)}`;
}

async function fetchFacts() {
  try {
    const r = await fetch(`view.json?${query(view)}`);
    if (!r.ok) throw new Error(await r.text());
    facts = await r.json();
    $("labels-row").hidden = !facts.labels_available;
    showControls();
    drawOverview();
  } catch (e) {
    showStatus(e.message.trim(), true);
  }
}

function showStatus(text, error) {
  statusLine.textContent = text;
  statusLine.classList.toggle("error", !!error);
}

// The value a control shows: the user's, else the one the server chose.
function shown(key) {
  if (key in view.keys) return Number(view.keys[key]);
  if (!facts) return NaN;
  const c = facts.camera, l = facts.light;
  return {
    "camera.heading_deg": c.heading_deg, "camera.tilt_deg": c.tilt_deg, "camera.fov_deg": c.fov_deg,
    "camera.distance_m": c.distance_m, "light.azimuth_deg": l.azimuth_deg,
    "light.altitude_deg": l.altitude_deg, "terrain.exaggeration_low": facts.exaggeration[0],
    "terrain.exaggeration_high": facts.exaggeration[1],
  }[key];
}

function showControls() {
  for (const input of controls.querySelectorAll("input[type=range]")) {
    const key = input.name, v = shown(key);
    if (!Number.isFinite(v)) continue;
    const km = key === "camera.distance_m";
    input.value = km ? Math.log10(v / 1000) * 25 : v;
    if (km) { input.min = 0; input.max = 75; }  // 1 km to 1000 km on a log scale
    const out = controls.querySelector(`output[data-for="${key}"]`);
    out.textContent = km ? (v / 1000).toFixed(1) : v.toFixed(key.includes("exaggeration") ? 1 : 1);
    input.closest("label").classList.toggle("auto", !(key in view.keys));
  }
  controls.style.value = view.style;
  controls.labels.checked = view.labels;
  undoButton.disabled = history.length === 0;
}

function change(mutate, dragging) {
  history.push(JSON.parse(JSON.stringify(view)));
  if (history.length > 200) history.shift();
  mutate(view);
  showControls();
  refresh(dragging);
}

function round(v, digits) {
  const f = 10 ** digits;
  return Math.round(v * f) / f;
}

controls.addEventListener("input", (e) => {
  const t = e.target;
  if (t.type === "range") {
    const km = t.name === "camera.distance_m";
    const v = km ? round(1000 * 10 ** (Number(t.value) / 25), 0) : Number(t.value);
    change((s) => { s.keys[t.name] = v; }, true);
  } else if (t.name === "style") {
    change((s) => { s.style = t.value; });
  } else if (t.name === "labels") {
    change((s) => { s.labels = t.checked; });
  }
});

undoButton.addEventListener("click", () => {
  if (!history.length) return;
  view = history.pop();
  showControls();
  refresh(false);
});

// Drag the picture to orbit (heading), the wheel to move in and out (distance).
let drag = null;
preview.addEventListener("pointerdown", (e) => {
  if (!facts) return;
  drag = { x: e.clientX, heading: shown("camera.heading_deg"), first: true };
  preview.setPointerCapture(e.pointerId);
  preview.classList.add("dragging");
});
preview.addEventListener("pointermove", (e) => {
  if (!drag) return;
  const heading = (((drag.heading - (e.clientX - drag.x) * 0.3) % 360) + 360) % 360;
  const apply = (s) => { s.keys["camera.heading_deg"] = round(heading, 1); };
  if (drag.first) { change(apply, true); drag.first = false; } else { apply(view); showControls(); refresh(true); }
});
const endDrag = () => { drag = null; preview.classList.remove("dragging"); };
preview.addEventListener("pointerup", endDrag);
preview.addEventListener("pointercancel", endDrag);
preview.addEventListener("wheel", (e) => {
  if (!facts) return;
  e.preventDefault();
  const d = shown("camera.distance_m") * (e.deltaY > 0 ? 1.1 : 1 / 1.1);
  change((s) => { s.keys["camera.distance_m"] = round(d, 0); }, true);
}, { passive: false });

// The overview: the DEM from above, the camera, its line of sight and the footprint.
function drawOverview() {
  const g = overview.getContext("2d");
  if (facts) { overview.width = facts.overview.width; overview.height = facts.overview.height; }
  g.clearRect(0, 0, overview.width, overview.height);
  if (overviewImage.complete) g.drawImage(overviewImage, 0, 0);
  if (!facts) return;
  const f = facts.footprint;
  if (f.length > 2) {
    g.beginPath();
    g.moveTo(f[0][0], f[0][1]);
    for (const [x, y] of f) g.lineTo(x, y);
    g.closePath();
    g.fillStyle = "rgba(200, 60, 30, 0.15)";
    g.fill();
    g.strokeStyle = "#c83c1e";
    g.lineWidth = 1.5;
    g.stroke();
  }
  const [tx, ty] = facts.camera.target, [ex, ey] = shownEye();
  g.beginPath(); g.moveTo(ex, ey); g.lineTo(tx, ty);
  g.strokeStyle = "#333"; g.setLineDash([4, 3]); g.stroke(); g.setLineDash([]);
  g.beginPath(); g.arc(ex, ey, 6, 0, 2 * Math.PI); g.fillStyle = "#c83c1e"; g.fill();
  g.strokeStyle = "#fff"; g.stroke();
}
// Where the camera is drawn: at its place, or, when the automatic distance puts it beyond the
// overview, on the overview's edge along its line of sight (and dragged from there).
function shownEye() {
  const [ex, ey] = facts.camera.eye, [tx, ty] = facts.camera.target, m = 8;
  const w = overview.width - m, h = overview.height - m;
  let t = 1;  // the share of the way from the target to the eye that stays inside
  const dx = ex - tx, dy = ey - ty;
  if (tx + dx > w) t = Math.min(t, (w - tx) / dx);
  if (tx + dx < m) t = Math.min(t, (m - tx) / dx);
  if (ty + dy > h) t = Math.min(t, (h - ty) / dy);
  if (ty + dy < m) t = Math.min(t, (m - ty) / dy);
  t = Math.max(0, t);
  return [tx + dx * t, ty + dy * t];
}
overviewImage.onload = drawOverview;
overviewImage.src = "overview.png";

function overviewPoint(e) {
  const r = overview.getBoundingClientRect();
  return [((e.clientX - r.left) * overview.width) / r.width, ((e.clientY - r.top) * overview.height) / r.height];
}
// Compass bearing from a to b on the overview (north up).
const bearing = (a, b) => ((Math.atan2(b[0] - a[0], a[1] - b[1]) * 180) / Math.PI + 360) % 360;

let cameraDrag = null;
overview.addEventListener("pointerdown", (e) => {
  if (!facts) return;
  const p = overviewPoint(e), eye = facts.camera.eye, drawn = shownEye();
  if (Math.hypot(p[0] - drawn[0], p[1] - drawn[1]) < 12) {
    cameraDrag = { first: true };
    overview.setPointerCapture(e.pointerId);
    return;
  }
  // Click to aim: look from the camera towards the point.
  change((s) => { s.keys["camera.heading_deg"] = round(bearing(eye, p), 1); });
});
overview.addEventListener("pointermove", (e) => {
  if (!cameraDrag) return;
  // Drag the camera: it looks at the view's target from where it is dropped.
  const p = overviewPoint(e), target = facts.camera.target;
  const ground = Math.hypot(p[0] - target[0], p[1] - target[1]) * facts.overview.metres_per_px;
  const tilt = (shown("camera.tilt_deg") * Math.PI) / 180;
  const apply = (s) => {
    s.keys["camera.heading_deg"] = round(bearing(p, target), 1);
    s.keys["camera.distance_m"] = round(Math.max(500, ground / Math.cos(tilt)), 0);
  };
  if (cameraDrag.first) { change(apply, true); cameraDrag.first = false; } else { apply(view); showControls(); refresh(true); }
  facts.camera.eye = p;
  drawOverview();
});
overview.addEventListener("pointerup", () => { cameraDrag = null; });

// Render: the final picture in the background, its progress streamed, then the file.
$("render").addEventListener("submit", async (e) => {
  e.preventDefault();
  const form = e.target, extra = { format: form.format.value };
  if (form.print.value.trim()) {
    extra.print = form.print.value.trim();
    if (form.dpi.value.trim()) extra.dpi = form.dpi.value.trim();
  } else {
    extra.size = form.size.value.trim();
  }
  const status = $("render-status"), bar = $("render-progress");
  status.classList.remove("error");
  status.textContent = "starting…";
  const r = await fetch(`render?${query(view, extra)}`, { method: "POST" });
  if (!r.ok) {
    status.textContent = (await r.text()).trim();
    status.classList.add("error");
    return;
  }
  const job = await r.json();
  bar.hidden = false;
  const events = new EventSource(`render/${job.id}/events`);
  events.onmessage = (m) => {
    const j = JSON.parse(m.data);
    bar.value = j.progress;
    if (j.state === "running") {
      status.textContent = `painting: ${j.stage || "…"}`;
    } else {
      events.close();
      bar.hidden = true;
      if (j.state === "done") {
        status.innerHTML = "";
        const a = document.createElement("a");
        a.href = `render/${j.id}/file`;
        a.id = "render-file";
        a.textContent = `panorama.${j.format}`;
        a.download = `panorama.${j.format}`;
        status.append(`painted in ${j.seconds.toFixed(1)} s: `, a);
      } else {
        status.textContent = j.error;
        status.classList.add("error");
      }
    }
  };
});

window.addEventListener("resize", () => refresh(false));
fetchFacts().then(() => refresh(false));
