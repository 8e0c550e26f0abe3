// The vhc view page. X_ITE shows the compiled X3D; this script owns the clock: it
// switches the scene's TimeSensors off and sets every interpolator's fraction itself,
// so the slider, play/pause and the curve's cursor all show the same time.
// State for tests: body[data-status] is "loading" | "ready" | "error",
// body[data-version] the server's version shown, body[data-time] the time drawn.
"use strict";

const $ = (id) => document.getElementById(id);
const page = { state: null, interpolators: [], playing: true, time: 0, last: null, curve: null };

async function getJSON(url) {
  const response = await fetch(url, { cache: "no-store" });
  return response.json();
}

function showDiagnostics(text) {
  $("diagnostics").textContent = text || "no problems";
}

async function loadScene(state) {
  document.body.dataset.status = "loading";
  const browser = X3D.getBrowser($("canvas"));
  await browser.loadURL(new X3D.MFString(state.scene));
  const scene = browser.currentScene;
  // Every ROUTE from a TimeSensor's fraction_changed names an interpolator to drive.
  const timers = new Set();
  page.interpolators = [];
  for (const route of scene.routes) {
    if (route.sourceField === "fraction_changed") {
      timers.add(route.sourceNode);
      page.interpolators.push(route.destinationNode);
    }
  }
  for (const timer of timers) timer.enabled = false;
  setTime(page.time);
}

function setTime(t) {
  const state = page.state;
  const duration = state && state.duration > 0 ? state.duration : 0;
  page.time = Math.min(Math.max(t, 0), duration);
  const fraction = duration > 0 ? page.time / duration : 0;
  for (const node of page.interpolators) node.set_fraction = fraction;
  $("time").value = String(page.time);
  $("clock").textContent = page.time.toFixed(3) + " s";
  document.body.dataset.time = page.time.toFixed(6);
  drawCurve();
}

function tick(now) {
  if (page.playing && page.state && page.state.ok && page.state.duration > 0) {
    if (page.last !== null) {
      let t = page.time + (now - page.last) / 1000;
      if (t > page.state.duration) t = page.state.loop ? t % page.state.duration : page.state.duration;
      setTime(t);
    }
  }
  page.last = now;
  requestAnimationFrame(tick);
}

function markKeys(state) {
  const keys = $("keys");
  keys.textContent = "";
  for (const t of state.key_times) {
    const mark = document.createElement("span");
    mark.style.left = (state.duration > 0 ? (100 * t) / state.duration : 0) + "%";
    mark.title = t.toFixed(3) + " s";
    keys.appendChild(mark);
  }
}

function fillPicker(state) {
  const select = $("dof");
  const previous = select.value;
  select.textContent = "";
  for (const dof of state.dofs) {
    const option = document.createElement("option");
    option.value = dof.name;
    option.textContent = dof.name + " (" + dof.unit + ")";
    select.appendChild(option);
  }
  if (state.dofs.some((d) => d.name === previous)) select.value = previous;
}

async function loadCurve() {
  const dof = $("dof").value;
  page.curve = dof ? await getJSON("/api/curve?dof=" + encodeURIComponent(dof)) : null;
  drawCurve();
}

function drawCurve() {
  const canvas = $("curve");
  const g = canvas.getContext("2d");
  g.clearRect(0, 0, canvas.width, canvas.height);
  const c = page.curve;
  if (!c || !c.times || !c.times.length) return;
  const pad = { l: 44, r: 8, t: 10, b: 22 };
  const w = canvas.width - pad.l - pad.r, h = canvas.height - pad.t - pad.b;
  let lo = Math.min(...c.values), hi = Math.max(...c.values);
  if (c.limits) {
    if (c.limits[0] !== null) lo = Math.min(lo, c.limits[0]);
    if (c.limits[1] !== null) hi = Math.max(hi, c.limits[1]);
  }
  if (hi - lo < 1e-9) { lo -= 1; hi += 1; }
  const t1 = c.times[c.times.length - 1] || 1;
  const x = (t) => pad.l + (w * t) / t1;
  const y = (v) => pad.t + h - (h * (v - lo)) / (hi - lo);
  if (c.limits) {
    const top = c.limits[1] === null ? hi : c.limits[1], bottom = c.limits[0] === null ? lo : c.limits[0];
    g.fillStyle = "#d9e4f2";
    g.fillRect(pad.l, y(top), w, y(bottom) - y(top));
  }
  g.strokeStyle = "#999"; g.fillStyle = "#444"; g.font = "11px sans-serif";
  g.strokeRect(pad.l, pad.t, w, h);
  g.fillText(hi.toPrecision(3), 2, pad.t + 8); g.fillText(lo.toPrecision(3), 2, pad.t + h);
  g.fillText(c.unit, 2, pad.t + h / 2); g.fillText(t1.toFixed(2) + " s", pad.l + w - 34, canvas.height - 6);
  g.strokeStyle = "#1f5fa8"; g.lineWidth = 1.5; g.beginPath();
  c.times.forEach((t, i) => (i ? g.lineTo(x(t), y(c.values[i])) : g.moveTo(x(t), y(c.values[i]))));
  g.stroke();
  g.fillStyle = "#d62728";
  c.times.forEach((t, i) => { if (c.outside[i]) g.fillRect(x(t) - 1.5, y(c.values[i]) - 1.5, 3, 3); });
  g.fillStyle = "#1f5fa8";
  c.key_times.forEach((t, i) => { g.beginPath(); g.arc(x(t), y(c.key_values[i]), 3, 0, 2 * Math.PI); g.fill(); });
  g.strokeStyle = "#222"; g.lineWidth = 1; g.beginPath();
  g.moveTo(x(page.time), pad.t); g.lineTo(x(page.time), pad.t + h); g.stroke();
}

async function poll() {
  try {
    const state = await getJSON("/api/state");
    if (!page.state || state.version !== page.state.version) await apply(state);
  } catch (error) {
    $("diagnostics").textContent = "vhc view: lost the server (" + error + ")";
  }
  setTimeout(poll, 500);
}

async function apply(state) {
  page.state = state;
  showDiagnostics(state.diagnostics);
  if (!state.ok) {
    page.curve = null; // the last good curve would be as stale as the figure
    drawCurve();
    $("broken").hidden = false;
    $("canvas").style.visibility = "hidden";
    document.body.dataset.status = "error";
    document.body.dataset.version = String(state.version);
    return;
  }
  $("broken").hidden = true;
  $("canvas").style.visibility = "visible";
  $("title").textContent = (state.motion || state.skeleton) + " — vhc view";
  $("file").textContent = state.file;
  $("time").max = String(state.duration || 0);
  markKeys(state);
  fillPicker(state);
  await loadScene(state);
  await loadCurve();
  document.body.dataset.version = String(state.version);
  document.body.dataset.status = "ready";
}

$("play").addEventListener("click", () => {
  page.playing = !page.playing;
  $("play").textContent = page.playing ? "pause" : "play";
});
$("time").addEventListener("input", () => {
  page.playing = false;
  $("play").textContent = "play";
  setTime(parseFloat($("time").value));
});
$("dof").addEventListener("change", loadCurve);
requestAnimationFrame(tick);
poll();
