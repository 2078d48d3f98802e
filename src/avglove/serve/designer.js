// The glove designer page. Every string from the server, a file name or the URL reaches the page as text
// (textContent, new Option, setAttribute), never as markup.
"use strict";
const state = { config: null, values: {}, invalid: new Set(), request: 0, inFlight: false, pending: false,
  front: null, runs: [] };
const $ = (id) => document.getElementById(id);
const STEPS = 1000;
const SVG = "http://www.w3.org/2000/svg";

function toSlider(v, spec) {
  const lo = spec.log ? Math.log10(spec.lower) : spec.lower, hi = spec.log ? Math.log10(spec.upper) : spec.upper;
  const x = spec.log ? Math.log10(Math.max(v, spec.lower)) : v;
  return Math.round(Math.min(Math.max((x - lo) / (hi - lo), 0), 1) * STEPS);
}
function fromSlider(s, spec) {
  const lo = spec.log ? Math.log10(spec.lower) : spec.lower, hi = spec.log ? Math.log10(spec.upper) : spec.upper;
  const x = lo + (hi - lo) * s / STEPS;
  return Number((spec.log ? Math.pow(10, x) : x).toPrecision(6));
}
function fmt(v) { return Number(v).toPrecision(4); }
function el(tag, attributes, text) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attributes || {})) node.setAttribute(k, String(v));
  if (text !== undefined) node.textContent = String(text);
  return node;
}
function svgEl(tag, attributes, text) {
  const node = document.createElementNS(SVG, tag);
  for (const [k, v] of Object.entries(attributes || {})) node.setAttribute(k, String(v));
  if (text !== undefined) node.textContent = String(text);
  return node;
}

// messages: one per source (the design, a field, the URL, the runs), shown together
const messages = new Map();
function say(source, text) {
  if (text) messages.set(source, text); else messages.delete(source);
  $("error").textContent = Array.from(messages.values()).join("\n");
}
function markStale(stale) {
  $("results").classList.toggle("stale", stale);
  $("stale").hidden = !stale;
}

function buildControls() {
  const box = $("variables");
  for (const spec of state.config.variables) {
    const row = el("div", { class: "variable" });
    row.append(el("label", { for: `value-${spec.name}` }, spec.name));
    const slider = el("input", { id: `slider-${spec.name}`, type: "range", min: 0, max: STEPS, step: 1,
      "aria-label": spec.name });
    const field = el("input", { id: `value-${spec.name}`, type: "number", step: "any" });
    row.append(slider, field);
    row.append(el("span", { class: "unit" }, `${spec.unit}, ${spec.log ? "log" : "linear"} slider ${spec.lower} to ${spec.upper}`));
    row.append(el("span", { class: "hint", id: `hint-${spec.name}` }));
    box.appendChild(row);
    slider.addEventListener("input", () => { setValue(spec.name, fromSlider(Number(slider.value), spec)); schedule(); });
    field.addEventListener("change", () => {
      const text = field.value.trim();
      const v = Number(text);
      if (text === "" || !Number.isFinite(v)) {
        state.invalid.add(spec.name);
        field.classList.add("invalid");
        say(`field-${spec.name}`, `${spec.name}: enter a number (${spec.unit}); the design is not evaluated until then`);
        markStale(true);
        return;
      }
      setValue(spec.name, v);
      schedule();
    });
  }
}
function setValue(name, v) {
  const spec = state.config.variables.find((s) => s.name === name);
  state.values[name] = v;
  state.invalid.delete(name);
  say(`field-${name}`, "");
  const field = $(`value-${name}`);
  field.value = String(v);
  field.classList.remove("invalid");
  if (spec) {
    $(`slider-${name}`).value = String(toSlider(v, spec));
    const hint = $(`hint-${name}`);
    if (v < spec.lower || v > spec.upper) {
      hint.textContent = `${name} = ${v} is ${v < spec.lower ? "below" : "above"} the slider's range: ` +
        `the slider shows its ${v < spec.lower ? "lower" : "upper"} end; type a value to keep it`;
    } else {
      hint.textContent = "";
    }
  }
  updateLink();
}
function changes() {
  const out = {};
  for (const spec of state.config.variables) if (state.values[spec.name] !== spec.gel_glove) out[spec.name] = state.values[spec.name];
  return out;
}
function updateLink() {
  const q = new URLSearchParams(changes());
  $("share-link").setAttribute("href", `${location.pathname}?${q.toString()}`);
}
function schedule() {  // send now; while a request is in flight, send only the latest design when it returns
  if (state.invalid.size) return;
  if (state.inFlight) { state.pending = true; return; }
  evaluate();
}

async function evaluate() {
  const id = ++state.request;
  state.inFlight = true;
  document.body.dataset.busy = "1";
  try {
    let data, ok;
    try {
      const response = await fetch("/api/evaluate", { method: "POST", headers: { "Content-Type": "application/json" },
        body: JSON.stringify({ parameters: changes(), n_frequencies: 400 }) });
      ok = response.ok;
      data = await response.json();
    } catch (error) {
      ok = false;
      data = { error: `the server did not answer (${error.message})` };
    }
    if (id !== state.request) return;
    if (!ok) {
      say("design", data.error);
      markStale(true);
      document.body.dataset.failures = String(Number(document.body.dataset.failures || 0) + 1);
      return;
    }
    say("design", "");
    markStale(state.invalid.size > 0);
    draw("palm", data); draw("finger", data); tables(data);
    document.body.dataset.updates = String(Number(document.body.dataset.updates || 0) + 1);
  } finally {
    state.inFlight = false;
    if (state.pending) { state.pending = false; evaluate(); } else if (id === state.request) delete document.body.dataset.busy;
  }
}

function draw(site, data) {
  const svg = $(`plot-${site}`), W = 460, H = 300, m = 36;
  const f = data.frequency_hz, y = data[site].relative, ref = data[site].gel_glove;
  const lo = Math.log10(f[0]), hi = Math.log10(f[f.length - 1]);
  const ymax = Math.max(1.2, ...y, ...ref) * 1.12;
  const X = (v) => m + (Math.log10(v) - lo) / (hi - lo) * (W - m - 8), Y = (v) => H - m + 8 - v / ymax * (H - m);
  const path = (vals) => vals.map((v, i) => `${i ? "L" : "M"}${X(f[i]).toFixed(1)},${Y(v).toFixed(1)}`).join("");
  svg.replaceChildren();
  for (const t of [1, 10, 100, 1000]) if (t >= f[0] && t <= f[f.length - 1]) {
    svg.append(svgEl("line", { x1: X(t), x2: X(t), y1: 8, y2: H - m + 8, stroke: "#eee" }));
    svg.append(svgEl("text", { x: X(t), y: H - m + 22, "font-size": 10, "text-anchor": "middle" }, t));
  }
  const step = ymax > 4 ? 1 : ymax > 2 ? 0.5 : 0.2;
  for (let t = 0; t <= ymax; t += step) {
    svg.append(svgEl("line", { x1: m, x2: W - 8, y1: Y(t), y2: Y(t), stroke: "#f3f3f3" }));
    svg.append(svgEl("text", { x: m - 4, y: Y(t) + 3, "font-size": 10, "text-anchor": "end" }, t.toFixed(1)));
  }
  svg.append(svgEl("line", { x1: m, x2: W - 8, y1: Y(1), y2: Y(1), stroke: "#999", "stroke-dasharray": "3,3" }));
  svg.append(svgEl("path", { id: `ref-${site}`, d: path(ref), fill: "none", stroke: "#aaa", "stroke-width": 1.5 }));
  svg.append(svgEl("path", { id: `curve-${site}`, d: path(y), fill: "none", stroke: "#e07b1a", "stroke-width": 2 }));
  svg.append(svgEl("text", { x: (W + m) / 2, y: H - 2, "font-size": 11, "text-anchor": "middle" }, "frequency f (Hz)"));
  svg.append(svgEl("text", { x: 10, y: H / 2, "font-size": 11, transform: `rotate(-90 10 ${H / 2})`,
    "text-anchor": "middle" }, `relative T_${site[0]} (-)`));
  // the legend, bottom left: below T = 1, where the curves of a glove start
  const legend = svgEl("g", { class: "legend", id: `legend-${site}` });
  const entries = [["design", "#e07b1a", ""], ["gel glove (Table 4.1)", "#aaa", ""], ["T = 1", "#999", "3,3"]];
  entries.forEach(([label, colour, dash], i) => {
    const yy = H - m - 36 + 13 * i;
    legend.append(svgEl("line", { x1: m + 10, x2: m + 32, y1: yy, y2: yy, stroke: colour, "stroke-width": 2,
      "stroke-dasharray": dash || "none" }));
    legend.append(svgEl("text", { x: m + 37, y: yy + 3, "font-size": 10 }, label));
  });
  svg.append(legend);
  svg.dataset.samples = JSON.stringify(y.slice(0, 5));
}

function tables(data) {
  const body = $("weighted").querySelector("tbody");
  body.replaceChildren();
  for (const [name, w] of Object.entries(data.weighted)) {
    const row = el("tr");
    row.append(el("td", {}, name), el("td", {}, `${w.bands[0]}-${w.bands[w.bands.length - 1]}`));
    row.append(el("td", { id: `T_pw-${name}`, "data-value": w.T_pw }, fmt(w.T_pw)));
    row.append(el("td", { id: `T_fw-${name}`, "data-value": w.T_fw }, fmt(w.T_fw)));
    body.append(row);
  }
  const s = data.screen;
  $("verdict").textContent = s.verdict === "pass" ? "pass" : "fail";
  $("verdict").className = s.verdict === "pass" ? "pass" : "fail";
  $("screen-details").replaceChildren(
    el("div", {}, `weighted: T_M = ${fmt(s.weighted.T_M)} (<= 0.90), T_H = ${fmt(s.weighted.T_H)} (<= 0.60)`),
    el("div", {}, `ISO 10819:2013 band mean: TR_M = ${fmt(s.band_mean.TR_M)}, TR_H = ${fmt(s.band_mean.TR_H)}`));
}

async function fetchJson(url) {
  const response = await fetch(url);
  let data;
  try { data = await response.json(); } catch (error) { data = { error: `${url}: the reply is not JSON` }; }
  return [response.ok, data];
}

async function loadRuns() {
  const [ok, data] = await fetchJson("/api/runs");
  const run = $("run");
  run.replaceChildren();
  if (!ok) { say("runs", data.error); return; }
  state.runs = data.runs;
  for (const r of data.runs) run.append(new Option(r.label || r.run, r.run));
  if (!data.runs.length) run.append(new Option("(no runs)", ""));
  run.onchange = fillRanges;
  fillRanges();
}
function fillRanges() {
  const entry = state.runs.find((r) => r.run === $("run").value);
  const range = $("range");
  range.replaceChildren();
  if (entry) for (const r of entry.ranges) range.append(new Option(r, r));
  range.onchange = loadFront;
  loadFront();
}
function clearFront() {
  state.front = null;
  $("point").max = "0";
  $("point-info").textContent = "";
  $("load-point").disabled = true;
}
async function loadFront() {
  if (!$("run").value || !$("range").value) { clearFront(); return; }
  const q = new URLSearchParams({ run: $("run").value, range: $("range").value });
  const [ok, data] = await fetchJson(`/api/pareto?${q}`);
  if (!ok || !data.points || !data.points.length) {
    clearFront();
    say("front", `run ${$("run").value}, range ${$("range").value}: ${ok ? "the front has no points" : data.error}`);
    return;
  }
  say("front", "");
  state.front = data;
  $("load-point").disabled = false;
  $("point").max = String(data.points.length - 1);
  $("point").oninput = showPoint;
  showPoint();
}
function showPoint() {
  if (!state.front) return;
  const p = state.front.points[Number($("point").value)];
  const shown = state.front.points.length, all = state.front.n_front || shown;
  const of = shown < all ? `${shown} evenly spaced of the front's ${all}` : `${shown}`;
  $("point-info").textContent = `point ${$("point").value} of ${of}: T_pw = ${fmt(p.T_pw)}, T_fw = ${fmt(p.T_fw)}`;
}

function fromUrl() {
  // URL parameters: design variables only, each a finite number; anything else is named and ignored
  const query = new URLSearchParams(location.search);
  const names = new Set(state.config.variables.map((s) => s.name));
  const problems = [];
  for (const [key, text] of query) {
    if (!names.has(key)) problems.push(`URL parameter ${JSON.stringify(key)} is not a design variable (ignored)`);
    else if (text.trim() === "" || !Number.isFinite(Number(text)))
      problems.push(`URL parameter ${key} = ${JSON.stringify(text)} is not a number (the gel glove's value is used)`);
  }
  say("url", problems.join("\n"));
  for (const spec of state.config.variables) {
    const text = query.get(spec.name);
    const v = text !== null && text.trim() !== "" && Number.isFinite(Number(text)) ? Number(text) : spec.gel_glove;
    setValue(spec.name, v);
  }
}

document.addEventListener("DOMContentLoaded", async () => {
  $("load-point").addEventListener("click", () => {
    if (!state.front) return;
    const p = state.front.points[Number($("point").value)];
    for (const [name, v] of Object.entries(p.parameters)) if (name in state.values) setValue(name, v);
    evaluate();
  });
  $("reset").addEventListener("click", () => { for (const s of state.config.variables) setValue(s.name, s.gel_glove); evaluate(); });
  const [ok, config] = await fetchJson("/api/config");
  if (!ok) { say("config", config.error); return; }
  state.config = config;
  buildControls();
  fromUrl();
  await evaluate();
  await loadRuns();
  document.body.dataset.ready = "1";
});
