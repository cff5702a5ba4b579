// The study explorer (viz/explorer.py): the chart of each robot's sweep, and the gait of the point clicked.
// Data: the JSON of #study-data (viz/explorer.study_data, viz/gait_digest.digest). Charts: Plotly; the walking
// stick figure: a canvas. The URL fragment (robot, gait, speed, compare=GAIT@SPEED) is read on load and on
// hashchange, and written on every click.
"use strict";

const STUDY = JSON.parse(document.getElementById("study-data").textContent);
const TAB10 = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
               "#bcbd22", "#17becf"];
const GREY = "#9a9a9a";
const BANDS_VIEW = "bands";
const HALF_STEPS = 2;  // the animation walks two half steps (one stride: each leg swings once), then loops
const STICK = { hip: 0, top: 1, left: [2, 3, 4, 5], right: [6, 7, 8, 9] };  // rows: knee, ankle, heel, toe
const MM = 1e-3;
const CURSOR_PERIOD = 250;  // ms between two moves of the histories' cursor while the animation plays
const HINTS = { chart: "Hover a point for its numbers; click it to open its gait. Hollow grey points are not " +
                       "optimal. ★ marks each gait's largest optimal speed; the strip under the chart is the " +
                       "cheapest gait at each speed.",
                bands: "Each robot's cheapest gait along the speed axis (of the speeds its sweep compared); hover " +
                       "a band for its speeds, or pick a robot above for its chart." };
const state = { view: null, open: null, compare: null, picking: false, t: 0, playing: false, last: null,
                listening: false };

function element(tag, attributes, children) {
  const node = document.createElement(tag);
  Object.entries(attributes || {}).forEach(([k, v]) => { if (k === "text") node.textContent = v; else node.setAttribute(k, v); });
  (children || []).forEach((child) => node.appendChild(child));
  return node;
}

function decoded(q) {
  const scale = (v) => (Array.isArray(v) ? v.map(scale) : v === null ? null : v * q.scale);
  return scale(q.values);
}

function number(x, digits) { return x === null ? "–" : String(Number(Number(x).toPrecision(digits))); }

function robotOf(key) { return STUDY.robots.find((r) => r.key === key); }
function pointOf(robot, key) { return robot.points.find((p) => p.key === key); }
// A gait's samples (viz/gait_digest.digest), carried as JSON text and parsed on first use; undefined: none.
function detailOf(robot, key) {
  if (typeof robot.details[key] === "string") robot.details[key] = JSON.parse(robot.details[key]);
  return robot.details[key];
}
function pointAt(robot, gait, speed) {
  return robot.points.find((p) => p.gait === Number(gait) && Math.abs(p.speed - Number(speed)) < 5e-4);
}

// ---- the page's frame ------------------------------------------------------------------------------------
function build() {
  const nav = element("nav", { id: "views" });
  STUDY.robots.forEach((robot) => {
    const button = element("button", { "data-view": robot.key, text: robot.label });
    button.addEventListener("click", () => { showView(robot.key); writeFragment(); });
    nav.appendChild(button);
  });
  if (STUDY.robots.length > 1) {
    const button = element("button", { "data-view": BANDS_VIEW, text: "all robots: the cheapest gait" });
    button.addEventListener("click", () => { showView(BANDS_VIEW); writeFragment(); });
    nav.appendChild(button);
  }
  const header = element("header", {}, [element("h1", { text: document.title }), nav]);
  if (STUDY.notes.length) {
    const list = element("ul", {}, STUDY.notes.map((note) => element("li", { text: note })));
    const notes = element("details", { id: "notes" }, [element("summary", { text: `${STUDY.notes.length} left out or incomplete` }), list]);
    header.appendChild(notes);
  }
  const chartPane = element("section", { id: "chart-pane" }, [
    element("div", { id: "chart" }), element("div", { id: "bands" }),
    element("p", { class: "hint", id: "hint" })]);
  const gaitPane = element("section", { id: "gait-pane", hidden: "" });
  gaitPane.innerHTML = `
    <h2 id="gait-title"></h2><div id="gait-facts"></div><div id="compare-facts"></div>
    <div class="controls">
      <button id="play">pause</button>
      <input type="range" id="time" min="0" max="1" step="0.001" value="0" aria-label="time">
      <span id="time-label"></span>
      <button id="compare">compare with…</button><button id="uncompare" hidden>end comparison</button>
    </div>
    <canvas id="stick" width="760" height="300"></canvas>
    <div id="histories"></div>
    <h3>What limits it</h3><div id="limits"></div>
    <h3>Watch it in 3-D (meshcat)</h3>
    <p>In <code id="play-where"></code>: <code id="play-command"></code> <button id="copy">copy</button>
    (add <code>--html FILE.html</code> for a page of its own)</p>`;
  document.body.appendChild(header);
  document.body.appendChild(element("main", {}, [chartPane, gaitPane]));
  document.getElementById("play").addEventListener("click", () => setPlaying(!state.playing));
  document.getElementById("time").addEventListener("input", (event) => {
    setPlaying(false);
    state.t = Number(event.target.value);
    drawFrame();
  });
  document.getElementById("compare").addEventListener("click", () => {
    state.picking = true;
    document.getElementById("hint").textContent = "Click a second point to compare it with the opened gait.";
  });
  document.getElementById("uncompare").addEventListener("click", () => { state.compare = null; openGait(); writeFragment(); });
  document.getElementById("copy").addEventListener("click", () => {
    const text = document.getElementById("play-command").textContent;
    if (navigator.clipboard) navigator.clipboard.writeText(text).catch(() => selectCommand());
    else selectCommand();
  });
}

function selectCommand() {
  const range = document.createRange();
  range.selectNodeContents(document.getElementById("play-command"));
  window.getSelection().removeAllRanges();
  window.getSelection().addRange(range);
}

// ---- the cost-speed chart ----------------------------------------------------------------------------------
// A point's customdata: its key, then what its hover shows (gait, speed, cost, step, duration, status, a note).
function hover(p, note) {
  return [p.key, STUDY.gaits[p.gait].label, number(p.speed, 4), number(p.cost, 5),
          number(p.step, 4), number(p.duration, 4), p.status + (p.status === "optimal" ? "" : ": " + p.message), note || ""];
}
const HOVER = "%{customdata[1]}<br>%{customdata[2]} m/s, cost %{customdata[3]} N² m s<br>step %{customdata[4]} m, " +
              "half step %{customdata[5]} s<br>%{customdata[6]}%{customdata[7]}<extra></extra>";

function chartTraces(robot) {
  const traces = [];
  const gaits = [...new Set(robot.points.map((p) => p.gait))].sort();
  gaits.forEach((gait) => {
    const style = STUDY.gaits[gait];
    const points = robot.points.filter((p) => p.gait === gait && p.status === "optimal");
    if (!points.length) return;
    traces.push({ type: "scatter", mode: "lines+markers", name: style.label, legendgroup: String(gait),
      x: points.map((p) => p.speed), y: points.map((p) => p.cost), customdata: points.map((p) => hover(p)),
      meta: "optimal", line: { color: style.color, dash: style.dash, width: 2 },
      marker: { symbol: style.symbol, size: 8, color: style.color }, hovertemplate: HOVER });
  });
  const failed = robot.points.filter((p) => p.status !== "optimal" && p.cost !== null);
  if (failed.length) {
    traces.push({ type: "scatter", mode: "markers", name: "not optimal (hollow)", x: failed.map((p) => p.speed),
      y: failed.map((p) => p.cost), customdata: failed.map((p) => hover(p)), meta: "failed",
      marker: { symbol: failed.map((p) => STUDY.gaits[p.gait].symbol + "-open"), size: 9, color: GREY, line: { width: 1.5 } },
      hovertemplate: HOVER });
  }
  const largest = robot.largest.map((l) => [pointAt(robot, l.gait, l.speed), "<br>★ its largest optimal speed" +
                                              (l.capped ? " (capped: the sweep tried no faster speed)" : "")]);
  traces.push({ type: "scatter", mode: "markers", name: "★ largest optimal speed", x: largest.map(([p]) => p.speed),
    y: largest.map(([p]) => p.cost), customdata: largest.map(([p, note]) => hover(p, note)), meta: "largest",
    hovertemplate: HOVER, marker: { symbol: "star-open", size: 18,
                                    color: largest.map(([p]) => STUDY.gaits[p.gait].color), line: { width: 1.5 } } });
  const bands = robot.bands;
  traces.push({ type: "bar", orientation: "h", yaxis: "y2", y: bands.map(() => "cheapest"), base: bands.map((b) => b.low),
    x: bands.map((b) => b.high - b.low), marker: { color: bands.map((b) => STUDY.gaits[b.gait].color) },
    showlegend: false, width: 0.8, meta: "band", text: bands.map((b) => String(b.gait)), textposition: "inside", textangle: 0,
    insidetextanchor: "middle", customdata: bands.map((b) => [STUDY.gaits[b.gait].label, b.from, b.to]),
    hovertemplate: "cheapest: %{customdata[0]}, %{customdata[1]}–%{customdata[2]} m/s<extra></extra>" });
  return traces;
}

function chartLayout(robot) {
  return { title: { text: `${robot.label}: cost of the gaits against speed`, font: { size: 15 } },
    margin: { l: 70, r: 10, t: 40, b: 45 }, hovermode: "closest", barmode: "overlay",
    xaxis: { title: { text: "walking speed (m/s)" }, zeroline: false, anchor: "y2" },
    yaxis: { title: { text: STUDY.cost_label }, type: "log", domain: [0.16, 1], tickformat: "~g", dtick: "D2" },
    yaxis2: { domain: [0, 0.07], showticklabels: true, fixedrange: true, type: "category" },
    legend: { orientation: "h", y: -0.14, font: { size: 11 } } };
}

function bandsView() {
  const traces = [];
  const labels = STUDY.robots.map((r) => r.label);
  Object.keys(STUDY.gaits).forEach((gait) => {
    const rows = [];
    STUDY.robots.forEach((robot) => robot.bands.filter((b) => String(b.gait) === gait).forEach((b) => rows.push([robot.label, b])));
    if (!rows.length) return;
    traces.push({ type: "bar", orientation: "h", name: STUDY.gaits[gait].label, y: rows.map((r) => r[0]),
      base: rows.map((r) => r[1].low), x: rows.map((r) => r[1].high - r[1].low), marker: { color: STUDY.gaits[gait].color },
      customdata: rows.map((r) => [r[1].from, r[1].to]), width: 0.6,
      hovertemplate: `%{y}: ${STUDY.gaits[gait].label}, %{customdata[0]}–%{customdata[1]} m/s<extra></extra>` });
  });
  return { traces, layout: { title: { text: "the cheapest gait at each speed, robot by robot", font: { size: 15 } },
    barmode: "overlay", margin: { l: 90, r: 10, t: 40, b: 45 }, xaxis: { title: { text: "walking speed (m/s)" } },
    yaxis: { categoryorder: "array", categoryarray: labels.slice().reverse() }, legend: { orientation: "h", y: -0.15 } } };
}

// The gait's pane beside the chart (the page's grid gets its second column), or the chart alone.
function showPane(shown) {
  const main = document.querySelector("main");
  if (main.classList.contains("open") === shown) return;
  main.classList.toggle("open", shown);
  if (!shown) setPlaying(false);
  document.getElementById("gait-pane").hidden = !shown;
  const chart = document.getElementById("chart");
  if (!chart.hidden && chart.data) Plotly.Plots.resize(chart);
}

function showView(key) {
  if (key !== state.view) { state.open = state.compare = null; state.picking = false; }
  state.view = key;
  document.querySelectorAll("#views button").forEach((b) => b.classList.toggle("active", b.dataset.view === key));
  const chart = document.getElementById("chart"), bands = document.getElementById("bands");
  chart.hidden = key === BANDS_VIEW;
  document.getElementById("hint").textContent = HINTS[key === BANDS_VIEW ? "bands" : "chart"];
  bands.hidden = key !== BANDS_VIEW;
  if (key === BANDS_VIEW) {
    showPane(false);
    const view = bandsView();
    return Plotly.react(bands, view.traces, view.layout, { responsive: true, displaylogo: false });
  }
  const robot = robotOf(key);
  if (!state.open) showPane(false);
  return Plotly.react(chart, chartTraces(robot), chartLayout(robot), { responsive: true, displaylogo: false })
    .then((plot) => {
      if (!state.listening) plot.on("plotly_click", clicked);  // once: Plotly.react keeps the handlers
      state.listening = true;
    });
}

function clicked(event) {
  const point = event.points[0];
  if (!point.customdata || point.data.meta === "band") return;
  const key = point.customdata[0];
  if (state.picking || (event.event && event.event.shiftKey && state.open)) {
    state.picking = false;
    state.compare = key === state.open ? null : key;
  } else {
    state.open = key;
    if (state.compare === key) state.compare = null;
  }
  openGait();
  writeFragment();
}

// ---- the fragment --------------------------------------------------------------------------------------------
function writeFragment() {
  const words = new URLSearchParams();
  words.set("robot", state.view);
  const robot = robotOf(state.view);
  if (robot && state.open) {
    const p = pointOf(robot, state.open);
    words.set("gait", p.gait);
    words.set("speed", p.speed);
    if (state.compare) { const c = pointOf(robot, state.compare); words.set("compare", `${c.gait}@${c.speed}`); }
  }
  history.replaceState(null, "", "#" + words.toString().replace(/%40/g, "@"));
}

function readFragment() {
  const words = new URLSearchParams(location.hash.slice(1));
  const asked = words.get("robot");
  const view = asked === BANDS_VIEW && STUDY.robots.length > 1 ? BANDS_VIEW : (robotOf(asked) ? asked : STUDY.robots[0].key);
  const robot = robotOf(view);
  return showView(view).then(() => {
    const p = robot && words.get("gait") && words.get("speed") ? pointAt(robot, words.get("gait"), words.get("speed")) : null;
    const [gait, speed] = (words.get("compare") || "").split("@");
    const c = p && gait && speed ? pointAt(robot, gait, speed) : null;
    state.open = p ? p.key : null;
    state.compare = c && c.key !== state.open ? c.key : null;
    if (state.open) openGait();
    else showPane(false);
  });
}

// ---- the opened gait --------------------------------------------------------------------------------------
function facts(robot, p) {
  return `${STUDY.gaits[p.gait].label}, ${p.speed} m/s: ${p.status}` +
         (p.cost === null ? "" : `, cost ${number(p.cost, 5)} N² m s`) +
         `, step ${number(p.step, 4)} m, half step ${number(p.duration, 4)} s` +
         (p.status === "optimal" ? "" : ` (${p.message})`);
}

function openGait() {
  const robot = robotOf(state.view);
  const p = pointOf(robot, state.open);
  const detail = detailOf(robot, p.key);
  showPane(true);
  document.getElementById("hint").textContent = "Click another point to open it; “compare with…” then a point " +
    "(or shift-click) overlays a second gait.";
  document.getElementById("gait-title").textContent = `${robot.label}, gait ${p.gait} at ${p.speed} m/s`;
  document.getElementById("gait-facts").textContent = facts(robot, p);
  const other = state.compare ? pointOf(robot, state.compare) : null;
  document.getElementById("compare-facts").textContent = other ? `compared with (faded, dotted): ${facts(robot, other)}` : "";
  document.getElementById("uncompare").hidden = !other;
  document.getElementById("play-command").textContent = p.play;
  document.getElementById("play-where").textContent = STUDY.play_folder;
  const missing = !detail;
  ["stick", "histories"].forEach((id) => { document.getElementById(id).hidden = missing; });
  document.querySelector(".controls").hidden = missing;
  if (missing) {
    setPlaying(false);
    document.getElementById("limits").textContent = p.status === "optimal" ? "its motion could not be read (see " +
      "what the page left out, above)" : "not optimal: the page carries the motion of optimal gaits only";
    document.getElementById("limits").className = "missing";
    return;
  }
  state.gait = prepare(detail, p);
  state.other = other && detailOf(robot, other.key) ? prepare(detailOf(robot, other.key), other) : null;
  const slider = document.getElementById("time");
  slider.max = String(HALF_STEPS * p.duration);
  slider.step = String(p.duration / 400);
  state.t = 0;
  state.cursor = null;  // until the histories of this gait are drawn
  fitView();
  drawFrame();
  drawHistories(robot, state.gait, state.other);
  drawLimits(detail);
  setPlaying(true);
}

function prepare(detail, point) {
  return { point, detail, t: detail.t, stick: detail.stick, duration: point.duration, step: point.step,
           tau: decoded(detail.tau), speed: decoded(detail.speed),
           feet: Object.fromEntries(Object.entries(detail.feet).map(([side, f]) => [side,
             { force: decoded(f.force), cop: decoded(f.cop), sole: decoded(f.sole), color: f.color }])) };
}

// ---- the stick figure --------------------------------------------------------------------------------------
function sampleAt(gait, tau) {
  const t = gait.t;
  let hi = t.findIndex((x) => x > tau);
  if (hi <= 0) hi = hi === 0 ? 1 : t.length - 1;
  const lo = hi - 1;
  const w = t[hi] > t[lo] ? Math.min(1, Math.max(0, (tau - t[lo]) / (t[hi] - t[lo]))) : 1;
  return gait.stick[lo].map((v, i) => (v + w * (gait.stick[hi][i] - v)) * MM);
}

function phaseAt(gait, tau) {
  const phases = gait.detail.phases;
  return phases.find((phase) => tau <= phase.end) || phases[phases.length - 1];
}

// The figure at walk time t: the half step k = floor(t / T), its legs exchanged when k is odd, k steps ahead.
function figureAt(gait, t) {
  const k = Math.floor(t / gait.duration + 1e-9);
  const tau = Math.min(t - k * gait.duration, gait.duration);
  const row = sampleAt(gait, tau);
  const point = (i) => [row[2 * i] + k * gait.step, row[2 * i + 1]];
  const legs = { left: STICK.left.map(point), right: STICK.right.map(point) };
  if (k % 2) [legs.left, legs.right] = [legs.right, legs.left];
  return { hip: point(STICK.hip), top: point(STICK.top), legs, tau, phase: phaseAt(gait, tau) };
}

function fitView() {
  const gaits = [state.gait, state.other].filter(Boolean);
  let x0 = Infinity, x1 = -Infinity, z1 = 0;
  gaits.forEach((gait) => gait.stick.forEach((row) => {
    for (let i = 0; i < row.length; i += 2) {
      x0 = Math.min(x0, row[i] * MM); x1 = Math.max(x1, row[i] * MM + (HALF_STEPS - 1) * gait.step);
      z1 = Math.max(z1, row[i + 1] * MM);
    }
  }));
  state.box = { x0: x0 - 0.1, x1: x1 + 0.1, z0: -0.08, z1: z1 + 0.08 };
}

function drawFigure(context, toCanvas, figure, alpha) {
  context.globalAlpha = alpha;
  context.strokeStyle = figure.phase.color;
  context.lineJoin = "round";
  const line = (points, width, dash) => {
    context.beginPath();
    context.setLineDash(dash);
    context.lineWidth = width;
    points.forEach((p, i) => { const [x, y] = toCanvas(p); if (i) context.lineTo(x, y); else context.moveTo(x, y); });
    context.stroke();
  };
  line([figure.hip, figure.top], 4, []);
  ["left", "right"].forEach((side) => {
    const [knee, ankle, heel, toe] = figure.legs[side];
    line([figure.hip, knee, ankle, heel, toe, ankle], 3, side === "left" ? [] : [7, 4]);
  });
  context.setLineDash([]);
  context.globalAlpha = 1;
}

function drawFrame() {
  const canvas = document.getElementById("stick");
  const context = canvas.getContext("2d");
  const strip = 34;
  const { x0, x1, z0, z1 } = state.box;
  const scale = Math.min(canvas.width / (x1 - x0), (canvas.height - strip) / (z1 - z0));
  const left = (canvas.width - scale * (x1 - x0)) / 2;
  const toCanvas = ([x, z]) => [left + scale * (x - x0), canvas.height - strip - scale * (z - z0)];
  context.clearRect(0, 0, canvas.width, canvas.height);
  context.strokeStyle = "#555"; context.lineWidth = 1;
  const [gx0, gy] = toCanvas([x0, 0]), [gx1] = toCanvas([x1, 0]);
  context.beginPath(); context.moveTo(gx0, gy); context.lineTo(gx1, gy); context.stroke();
  context.fillStyle = "#777"; context.font = "10px sans-serif";
  for (let x = Math.ceil(x0 * 10) / 10; x <= x1; x += 0.1) {
    const [px] = toCanvas([x, 0]);
    context.beginPath(); context.moveTo(px, gy); context.lineTo(px, gy + 5); context.stroke();
  }
  if (state.other) drawFigure(context, toCanvas, figureAt(state.other, state.t), 0.4);
  const figure = figureAt(state.gait, state.t);
  drawFigure(context, toCanvas, figure, 1);
  // The phases of the half step along the bottom, the instant shown marked.
  const T = state.gait.duration, width = canvas.width - 20, top = canvas.height - 22;
  state.gait.detail.phases.forEach((phase) => {
    context.fillStyle = phase.color;
    context.fillRect(10 + width * phase.start / T, top, width * (phase.end - phase.start) / T, 12);
    context.fillStyle = "#fff";
    context.fillText(phase.name, 14 + width * phase.start / T, top + 10);
  });
  context.fillStyle = "#000";
  context.fillRect(10 + width * figure.tau / T - 1, top - 3, 3, 18);
  context.fillStyle = "#333";
  context.fillText("left leg solid, right dashed" + (state.other ? "; the compared gait faded" : ""), 10, 14);
  moveCursor(figure.tau);
  const slider = document.getElementById("time");
  slider.value = String(state.t);
  document.getElementById("time-label").textContent =
    `t = ${state.t.toFixed(3)} s (half step ${Math.floor(state.t / T + 1e-9) + 1}: ${figure.phase.name})`;
}

// The histories' cursor at the instant tau (s) of the half step: on every change while paused, 4 times a second
// while playing (a relayout costs a few tens of ms).
function moveCursor(tau) {
  const now = performance.now();
  if (!state.cursor || (state.playing && now - state.cursor.at < CURSOR_PERIOD)) return;
  state.cursor.at = now;
  Plotly.relayout("histories", { [`shapes[${state.cursor.index}].x0`]: tau, [`shapes[${state.cursor.index}].x1`]: tau });
}

function setPlaying(playing) {
  state.playing = playing;
  document.getElementById("play").textContent = playing ? "pause" : "play";
  state.last = null;
  if (playing) requestAnimationFrame(tick);
}

function tick(now) {
  if (!state.playing) return;
  if (state.last !== null) state.t = (state.t + (now - state.last) / 1000) % (HALF_STEPS * state.gait.duration);
  state.last = now;
  drawFrame();
  requestAnimationFrame(tick);
}

// ---- the time histories, as viz/figures.time_history_figure draws them ------------------------------------
const PANELS = [["y", "joint torque (N m)", [0.78, 1]], ["y2", "joint speed (rad/s)", [0.53, 0.75]],
                ["y3", "ground reaction on the foot (N)", [0.28, 0.5]], ["y4", "centre of pressure (ZMP) x (m)", [0, 0.25]]];

function limitLine(axis, value, label, shapes, annotations) {
  shapes.push({ type: "line", xref: "paper", x0: 0, x1: 1, yref: axis, y0: value, y1: value,
                line: { color: "#8c8c8c", width: 1, dash: "dash" } });
  if (label) annotations.push({ xref: "paper", x: 1, xanchor: "right", yref: axis, y: value, text: label,
                                showarrow: false, font: { size: 9, color: "#555" }, yanchor: "bottom" });
}

// ± each joint limit, and one label of them all at the panel's top right.
function limitShapes(lines, axis, shapes, annotations) {
  lines.forEach((l) => [1, -1].forEach((sign) => limitLine(axis, sign * l.value, "", shapes, annotations)));
  annotations.push({ xref: "paper", x: 1, xanchor: "right", yref: axis + " domain", y: 1, yanchor: "top",
                     text: "limits (grey dashed): " + lines.map((l) => l.label).join(", "), showarrow: false,
                     font: { size: 9, color: "#555" }, bgcolor: "rgba(255,255,255,0.8)" });
}

function drawHistories(robot, gait, other) {
  const traces = [], shapes = [], annotations = [];
  const t = gait.t;
  gait.detail.joints.forEach((joint, j) => {
    const style = { color: TAB10[j], dash: joint.side === "left" ? "solid" : "dash", width: 1.6 };
    traces.push({ x: t, y: gait.tau[j], name: joint.name, legendgroup: joint.name, line: style, yaxis: "y" });
    traces.push({ x: t, y: gait.speed[j], name: joint.name, legendgroup: joint.name, showlegend: false, line: style, yaxis: "y2" });
    if (other) traces.push({ x: other.t, y: other.tau[j], name: `compared: ${joint.name}`, legendgroup: "compared",
      showlegend: j === 0, opacity: 0.55, line: { color: TAB10[j], dash: "dot", width: 1.6 }, yaxis: "y" });
  });
  Object.entries(gait.feet).forEach(([side, foot]) => {
    const group = `${side} foot`;
    traces.push({ x: t, y: foot.force[1], name: `${side} foot, vertical`, legendgroup: group, line: { color: foot.color }, yaxis: "y3" });
    traces.push({ x: t, y: foot.force[0], name: `${side} foot, horizontal`, legendgroup: group, line: { color: foot.color, dash: "dash" }, yaxis: "y3" });
    traces.push({ x: t, y: foot.cop, name: `${side} foot, centre of pressure`, legendgroup: group, line: { color: foot.color }, yaxis: "y4" });
    if (foot.sole[0].some((v) => v !== null)) {
      traces.push({ x: t, y: foot.sole[0], legendgroup: group, showlegend: false, hoverinfo: "skip", line: { width: 0 }, yaxis: "y4" });
      traces.push({ x: t, y: foot.sole[1], name: `${side} sole, heel to toe, while flat`, legendgroup: group, hoverinfo: "skip",
                    line: { width: 0 }, fill: "tonexty", fillcolor: foot.color + "26", yaxis: "y4" });
    }
  });
  limitShapes(robot.torque_lines, "y", shapes, annotations);
  limitShapes(robot.speed_lines, "y2", shapes, annotations);
  const least = gait.detail.min_normal_force;
  if (least !== null) limitLine("y3", least, `smallest vertical force ${least} N`, shapes, annotations);
  gait.detail.phases.forEach((phase, i) => {
    shapes.push({ type: "rect", xref: "x", yref: "paper", x0: phase.start, x1: phase.end, y0: 0, y1: 1, layer: "below",
                  fillcolor: i % 2 ? "#ebebeb" : "#ffffff", line: { width: 0 } });
    annotations.push({ xref: "x", x: (phase.start + phase.end) / 2, yref: "paper", y: 1.005, yanchor: "bottom",
                       text: `${i + 1}. ${phase.name}`, showarrow: false, font: { size: 10 } });
  });
  shapes.push({ type: "line", xref: "x", yref: "paper", x0: 0, x1: 0, y0: 0, y1: 1, line: { color: "#000", width: 1 } });
  const cursor = shapes.length - 1;  // the instant the stick figure shows (moveCursor)
  const layout = { margin: { l: 60, r: 10, t: 22, b: 40 }, hovermode: "x", shapes, annotations, showlegend: true,
    legend: { font: { size: 10 }, x: 1.02, y: 1, tracegroupgap: 2 }, xaxis: { title: { text: "time (s)" }, anchor: "y4" } };
  PANELS.forEach(([axis, title, domain]) => {
    layout["yaxis" + axis.slice(1)] = { title: { text: title, font: { size: 11 } }, domain, zeroline: false };
  });
  Plotly.react("histories", traces.map((trace) => ({ type: "scatter", mode: "lines", connectgaps: false, ...trace })),
               layout, { responsive: true, displaylogo: false })
    .then(() => { state.cursor = { index: cursor, at: -Infinity }; });
}

function drawLimits(detail) {
  const box = document.getElementById("limits");
  box.className = "";
  box.textContent = "";
  if (detail.limits === null) {
    box.className = "missing";
    box.textContent = "not recorded: this result was optimized before the result files recorded their binding " +
                      "limits (biped-gaits explain FILE computes them)";
    return;
  }
  if (!detail.limits.length) { box.textContent = "none binds: an unconstrained optimum"; return; }
  const head = element("tr", {}, ["limit", "joints", "dC/d(limit)", "cost change per +1 % of the limit", "where it binds"]
    .map((h) => element("th", { text: h })));
  const rows = detail.limits.map((l) => element("tr", {}, [l.limit, l.joints, l.sensitivity, l.worth, l.where]
    .map((cell) => element("td", { text: cell }))));
  box.appendChild(element("table", { id: "limits-table" }, [head, ...rows]));
}

// ---- start ------------------------------------------------------------------------------------------------
build();
readFragment().then(() => performance.mark("first-chart"));
window.addEventListener("hashchange", readFragment);
