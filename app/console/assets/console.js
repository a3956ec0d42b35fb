// The console: the form in, one POST /v1/schedule answer drawn out, and the actions on the
// request that answer was computed for. <main data-state> says idle|busy|done|error.

import { ApiError, call, getApiKey, setApiKey, url } from "./api.js";
import * as form from "./form.js";
import * as plots from "./plots.js";
import * as views from "./views.js";

const $ = (id) => document.getElementById(id);
const main = $("main");
const STORAGE = "pmc-console";

/** The request the result on screen was computed for, and that result. */
let shown = null; // {state, body, csv, adept, answer}
let compared = null; // the shown result's comparison (cleared with every new result)
let markPose = () => {};

function setState(el, state) {
  el.dataset.state = state;
  if (el === main) main.setAttribute("aria-busy", String(state === "busy"));
}

// ---- figures ---------------------------------------------------------------------------

const FIGURES = [
  ["psi", "Motor angle", (a) => `ψ (${a})`],
  ["psi_dot", "Motor speed", (a) => `ψ̇ (${a}/s)`],
  ["psi_ddot", "Motor acceleration", (a) => `ψ̈ (${a}/s²)`],
  ["torque", "Motor torque", () => "τ (N·m)"],
  ["ct", "Time-step scaling C_t", () => "C_t = dt′/dt"],
];
/** Which axis_limits quantities each figure marks. */
const MARKS = { psi_dot: ["velocity"], psi_ddot: ["acceleration", "jerk"], torque: ["torque"] };

function figure(parent, id, caption) {
  let fig = $(`fig-${id}`);
  if (!fig) {
    fig = document.createElement("figure");
    fig.id = `fig-${id}`;
    fig.className = "plot";
    const cap = document.createElement("figcaption");
    cap.textContent = caption;
    const chart = document.createElement("div");
    chart.className = "chart";
    const note = document.createElement("p");
    note.className = "note";
    fig.append(cap, chart, note);
    parent.append(fig);
  }
  return fig;
}

function limitLines(answer, quantity) {
  const check = answer.axis_limits?.scheduled?.[quantity];
  if (!check?.limit) return [];
  const unit = views.limitUnit(quantity, answer.units.angle);
  const distinct = [...new Set(check.limit)];
  return distinct.flatMap((v) => {
    const who = distinct.length > 1 ? ` (${plots.MOTORS.filter((_, i) => check.limit[i] === v).join(", ")})` : "";
    return [{ y: v, label: `limit ${plots.fmt(v)} ${unit}${who}` }, { y: -v, label: `−limit${who}` }];
  });
}

function drawSchedule(answer) {
  const box = $("time-plots");
  const angle = answer.units.angle;
  const exceed = views.limitReport(answer);
  for (const [id, caption, unit] of FIGURES) {
    const fig = figure(box, id, caption);
    const note = fig.querySelector(".note");
    const quantities = MARKS[id] || [];
    const marks = exceed.filter((e) => quantities.includes(e.quantity));
    fig.dataset.exceedances = JSON.stringify(marks);
    const vlines = marks.map((e) => ({ t: e.time, label: `${e.quantity === "jerk" ? "jerk " : ""}${e.motor} ${e.which}` }));
    if (id === "ct") {
      drawCt(fig, answer);
      continue;
    }
    const orig = id === "torque" ? answer.torque_original : answer.joints_original[id];
    const sched = id === "torque" ? answer.torque : answer.joints[id];
    if (!orig || !sched) { // never an empty chart shown as a result
      fig.querySelector(".chart").hidden = true;
      note.textContent = "No motor torques in this answer: they are computed with basis torque.";
      continue;
    }
    fig.querySelector(".chart").hidden = false;
    note.textContent = marks.length ? `Marked: ${vlines.map((v) => v.label).join("; ")} (first exceedance).` : "";
    const u = plots.timeChart(id, fig, { unit: unit(angle), series: plots.motorSeries() });
    const hlines = quantities.flatMap((q) => (q === "jerk" ? [] : limitLines(answer, q)));
    plots.update(u, plots.joined(answer.times_original, orig, answer.times, sched), { hlines, vlines });
  }
}

/** C_t on the unscheduled grid (dt'_k = C_t,k dt_k at t_k), its critical points on it. */
function drawCt(fig, answer) {
  const t = answer.times_original;
  const T = answer.cycle_time;
  const ct = answer.ct;
  const cps = answer.critical_points.map((p) => p.t * T + t[0]);
  const at = (x) => { // the curve's value at x, for the marker
    let k = 0;
    while (k < ct.length - 2 && t[k + 1] < x) k++;
    return ct[k] + ((ct[k + 1] - ct[k]) * (x - t[k])) / (t[k + 1] - t[k]);
  };
  const u = plots.timeChart("ct", fig, {
    unit: "C_t",
    series: [{ label: "C_t", stroke: "#222", width: 2 }, { label: "critical points", stroke: "#b00020", points: true }],
  });
  const data = plots.joinMany([[t.slice(0, -1), ct], [cps, cps.map(at)]]);
  plots.update(u, [data[0], data[1], data[2]], { hlines: [{ y: 1, label: "1: unscheduled" }] });
  const note = fig.querySelector(".note");
  note.textContent = answer.critical_points.length
    ? `Critical points (t/T, A, B/T): ${answer.critical_points.map((p) => `(${plots.fmt(p.t, 3)}, ${plots.fmt(p.A, 3)}, ${plots.fmt(p.B, 3)})`).join(", ")}.`
    : "No critical points in the answer (none asked, or 'optimal', whose C_t is its own).";
}

function draw(answer) {
  $("result-body").hidden = false;
  drawSchedule(answer);
  markPose = views.drawViews(answer);
  views.peaksTable($("torque-peaks-box"), "Torque peaks", answer.peaks.torque, "N·m");
  views.peaksTable($("acceleration-peaks-box"), "Acceleration peaks", answer.peaks.acceleration, `${answer.units.angle}/s²`);
  $("use-answer-cp").disabled = !answer.critical_points.length;
  const reduction = answer.peaks.torque ? answer.peaks.torque.reduction : answer.peaks.acceleration.reduction;
  $("status").textContent = `Scheduled: cycle time ${answer.cycle_time} s, ${answer.critical_points.length} critical point(s), peak ${answer.peaks.torque ? "torque" : "acceleration"} ${(100 * reduction).toFixed(1)} % lower; status ${answer.status}${answer.message ? ` (${answer.message})` : ""}; computed in ${answer.meta.computed_ms} ms.`;
  applyToggles();
}

// ---- schedule --------------------------------------------------------------------------

function saveState(state) {
  localStorage.setItem(STORAGE, JSON.stringify(state));
  const params = form.stateToParams(state);
  params.set("view", $("tab-toppra").getAttribute("aria-selected") === "true" ? "toppra" : "schedule");
  history.replaceState(null, "", `#${params}`);
}

async function adeptCycle(state) {
  const T = Number(state.cycle_time);
  const frequency = state.cycle_time === "" ? undefined : Number.isFinite(T) && T > 0 ? 1 / T : state.cycle_time;
  const { answer } = await call("GET", "v1/trajectories/adept", { query: { frequency, length: "mm", angle: "deg" } });
  return answer;
}

async function schedule() {
  form.clearErrors();
  const state = form.readState();
  saveState(state);
  setState(main, "busy");
  $("status").textContent = "Scheduling…";
  try {
    const request = { state };
    let answer;
    if (state.motion === "csv") {
      const file = $("csv_file").files[0];
      if (!file) throw new ApiError(0, { code: "no_file", message: "choose a CSV file", detail: { field: "body" } });
      request.csv = await file.text();
      request.file = file.name;
      ({ answer } = await call("POST", "v1/schedule", { csv: request.csv, query: form.csvQuery(state) }));
    } else {
      if (state.motion === "adept") request.adept = await adeptCycle(state);
      request.body = form.scheduleBody(state, request.adept);
      ({ answer } = await call("POST", "v1/schedule", { json: request.body }));
    }
    request.answer = answer;
    shown = request;
    compared = null; // the comparison on screen is an older result's: gone until redone
    $("toppra-table-box").replaceChildren();
    $("toppra-plots").hidden = true;
    $("toppra-status").textContent = "";
    setState($("panel-toppra"), "idle");
    draw(answer);
    setState(main, "done");
    for (const id of ["download-out", "store-out"]) { $(id).textContent = ""; setState($(id), "idle"); }
    $("copy-out").hidden = true;
    if ($("tab-toppra").getAttribute("aria-selected") === "true") compare();
  } catch (caught) {
    // a failure of the page itself is shown too (and still thrown, for the console)
    const error = caught instanceof ApiError ? caught : new ApiError(0, { code: "page_error", message: String(caught) });
    if (!(caught instanceof ApiError)) setTimeout(() => { throw caught; });
    $("result-body").hidden = true; // an old result is not shown as if it were this one's
    shown = null;
    if (error.status === 401) showKeyField();
    form.showError(error, state.motion);
    $("status").textContent = `No result: ${error.describe()}`;
    setState(main, "error");
  }
}

// ---- TOPP-RA ---------------------------------------------------------------------------

const METHOD_STYLES = {
  ct_auto: { stroke: "#222222", width: 2 },
  ct_given: { stroke: "#666666", width: 2, dash: [2, 3] },
  toppra_fixed_duration: { stroke: "#E69F00", width: 2, dash: [8, 4] },
  min_peak_bound: { stroke: "#56B4E9", width: 2, dash: [3, 3] },
  toppra_time_optimal: { stroke: "#8E44AD", width: 1.5, dash: [12, 3, 3, 3] },
};

async function compare() {
  const panel = $("panel-toppra");
  if (!shown) return;
  const current = shown;
  form.clearErrors();
  setState(panel, "busy");
  $("toppra-status").textContent = "Comparing with TOPP-RA…";
  try {
    const body = form.compareBody({ ...current.state, gridpoints: $("gridpoints").value.trim() }, current.adept, current.answer);
    const { answer } = await call("POST", "v1/compare/toppra", { json: body, query: { include: "profiles" } });
    if (current !== shown) return; // a newer result cleared the panel
    compared = answer;
    $("toppra-plots").hidden = false;
    views.toppraTable($("toppra-table-box"), answer);
    const names = Object.keys(METHOD_STYLES).filter((n) => answer.methods[n]?.profile);
    plots.MOTORS.forEach((motor, m) => {
      const fig = figure($("toppra-plots"), `toppra-${motor}`, `Motor ${motor} torque, each re-timing`);
      const id = `toppra-${motor}-${names.join("-")}`; // a chart per set of methods
      const old = fig.dataset.chart;
      if (old && old !== id) plots.destroy(old);
      fig.dataset.chart = id;
      const u = plots.timeChart(id, fig, {
        unit: "τ (N·m)",
        series: names.map((n) => ({ label: views.METHOD_LABELS[n], ...METHOD_STYLES[n] })),
      });
      const tables = names.map((n) => [answer.methods[n].profile.times, answer.methods[n].profile.torque.map((r) => r[m])]);
      const lim = answer.torque_limit[m];
      plots.update(u, plots.joinMany(tables), { hlines: [{ y: lim, label: `torque limit ${plots.fmt(lim)} N·m` }, { y: -lim, label: "−limit" }] });
    });
    $("toppra-status").textContent = `Compared on ${answer.gridpoints} gridpoints in ${answer.meta.computed_ms} ms; the bound on the peak torque at T is ${plots.fmt(answer.methods.min_peak_bound?.value)} N·m, C_t's peak is ${plots.fmt(answer.ct_auto_over_bound, 3)} times it.`;
    setState(panel, "done");
  } catch (error) {
    if (!(error instanceof ApiError)) throw error;
    form.showError(error, current.state.motion, "toppra-status");
    $("toppra-status").textContent = `No comparison: ${error.describe()}`;
    setState(panel, "error");
  }
}

function selectTab(which) {
  for (const name of ["schedule", "toppra"]) {
    const on = name === which;
    $(`tab-${name}`).setAttribute("aria-selected", String(on));
    $(`tab-${name}`).tabIndex = on ? 0 : -1;
    $(`panel-${name}`).hidden = !on;
  }
  if (shown) saveState(shown.state);
  if (which === "toppra" && shown && !compared && $("panel-toppra").dataset.state !== "busy") compare();
}

// ---- actions ---------------------------------------------------------------------------

function actionError(error, out) {
  if (!(error instanceof ApiError)) throw error;
  form.showError(error, shown?.state.motion, out.id);
  out.textContent = `Failed: ${error.describe()}`;
  setState(out, "error");
}

async function downloadCam() {
  const out = $("download-out");
  if (!shown) return;
  form.clearErrors();
  setState(out, "busy");
  const state = form.readState();
  const output = form.output(state);
  try {
    const { answer: blob } = shown.csv !== undefined
      ? await call("POST", "v1/schedule", {
        csv: shown.csv, accept: "text/csv", blob: true,
        query: { ...form.csvQuery(shown.state), period: state.period, fields: state.fields, decimals: state.decimals },
      })
      : await call("POST", "v1/schedule", { json: { ...shown.body, output }, accept: "text/csv", blob: true });
    const name = `cam-table-${state.period || "period"}s.csv`;
    const a = document.createElement("a");
    a.href = URL.createObjectURL(blob);
    a.download = name;
    document.body.append(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(a.href), 60_000);
    out.textContent = `Downloaded ${name} (${blob.size} bytes).`;
    setState(out, "done");
  } catch (error) {
    actionError(error, out);
  }
}

async function store() {
  const out = $("store-out");
  if (!shown) return;
  form.clearErrors();
  setState(out, "busy");
  try {
    const { answer } = shown.csv !== undefined
      ? await call("POST", "v1/schedules", { csv: shown.csv, query: form.csvQuery(shown.state) })
      : await call("POST", "v1/schedules", { json: shown.body });
    out.replaceChildren(`Stored as `);
    const id = document.createElement("code");
    id.id = "stored-id";
    id.textContent = answer.id;
    const link = document.createElement("a");
    link.href = new URL(answer.links.setpoints, url("")).href;
    link.textContent = "its setpoints";
    out.append(id, ` (${answer.created_at}): `, link, ".");
    setState(out, "done");
  } catch (error) {
    actionError(error, out);
  }
}

function shellQuote(text) {
  return `'${text.replace(/'/g, "'\\''")}'`;
}

async function copyRequest() {
  if (!shown) return;
  const key = $("api-key-field").hidden ? "" : ` -H "X-API-Key: $PMC_API_KEY"`;
  let json;
  let curl;
  if (shown.csv !== undefined) {
    const target = url("v1/schedule", form.csvQuery(shown.state));
    json = `(a text/csv body: the file ${shown.file}; its options are in the query)`;
    curl = `curl -s -X POST ${shellQuote(target.href)} -H 'Content-Type: text/csv'${key} --data-binary @${shellQuote(shown.file)}`;
  } else {
    const compact = JSON.stringify(shown.body);
    json = compact.length < 20_000 ? JSON.stringify(shown.body, null, 2) : compact;
    curl = `curl -s -X POST ${shellQuote(url("v1/schedule").href)} -H 'Content-Type: application/json'${key} --data ${shellQuote(compact)}`;
  }
  $("copy-json").value = json;
  $("copy-curl").value = curl;
  $("copy-out").hidden = false;
  setState($("copy-out"), "done");
  try {
    await navigator.clipboard.writeText(`${json}\n\n${curl}\n`);
    $("copy-note").textContent = "Copied the body and the curl line to the clipboard.";
  } catch {
    $("copy-note").textContent = "The clipboard is not available here: select the text above and copy it.";
  }
}

// ---- robots, API key, toggles -------------------------------------------------------------

function showKeyField() {
  $("api-key-field").hidden = false;
}

async function loadRobots() {
  const select = $("robot");
  const chosen = select.value;
  try {
    const { answer } = await call("GET", "v1/robots");
    select.replaceChildren(new Option("default", "default"));
    for (const r of answer.robots) select.append(new Option(`${r.name} (revision ${r.revision})`, r.name));
    if (![...select.options].some((o) => o.value === chosen)) select.append(new Option(chosen, chosen));
    select.value = chosen;
    return true;
  } catch (error) {
    if (!(error instanceof ApiError)) throw error;
    if (error.status === 401) {
      showKeyField();
      if (getApiKey()) form.showError(error, null);
      return false;
    }
    $("form-error").textContent = `The robot profiles could not be listed: ${error.describe()}`;
    $("form-error").hidden = false;
    return true;
  }
}

function applyToggles() {
  const motors = new Set([...document.querySelectorAll(".motor-toggles input:checked")].map((c) => c.value));
  const original = $("show-original").checked;
  const scheduled = $("show-scheduled").checked;
  plots.showSeries((label) => {
    const [motor, kind] = label.split(" ");
    if (!plots.MOTORS.includes(motor)) return true;
    return motors.has(motor) && (kind === "original" ? original : scheduled);
  });
}

function buildToggles() {
  const box = document.querySelector(".motor-toggles");
  plots.MOTORS.forEach((m, i) => {
    const label = document.createElement("label");
    const input = document.createElement("input");
    input.type = "checkbox";
    input.value = m;
    input.checked = true;
    const swatch = document.createElement("span");
    swatch.className = "swatch";
    swatch.setAttribute("aria-hidden", "true");
    swatch.style.background = plots.COLORS[i];
    label.append(input, swatch, ` ${m}`);
    box.append(label);
  });
  for (const input of document.querySelectorAll(".toolbar input[type=checkbox]")) input.addEventListener("change", applyToggles);
}

function wire() {
  form.initTables();
  buildToggles();
  $("form").addEventListener("submit", (e) => { e.preventDefault(); schedule(); });
  $("form").addEventListener("input", () => localStorage.setItem(STORAGE, JSON.stringify(form.readState())));
  $("motion").addEventListener("change", form.showMotionFields);
  $("critical").addEventListener("change", form.showMotionFields);
  $("api_key").addEventListener("change", async () => { setApiKey($("api_key").value.trim()); form.clearErrors(); await loadRobots(); });
  $("use-answer-cp").addEventListener("click", () => {
    if (!shown) return;
    form.setCriticalPoints(shown.answer.critical_points);
    $("critical").value = "table";
    form.showMotionFields();
  });
  $("download").addEventListener("click", downloadCam);
  $("store").addEventListener("click", store);
  $("copy").addEventListener("click", copyRequest);
  $("compare").addEventListener("click", compare);
  for (const name of ["schedule", "toppra"]) $(`tab-${name}`).addEventListener("click", () => selectTab(name));
  document.querySelector("[role=tablist]").addEventListener("keydown", (e) => {
    if (e.key !== "ArrowLeft" && e.key !== "ArrowRight") return;
    const next = $("tab-schedule").getAttribute("aria-selected") === "true" ? "toppra" : "schedule";
    selectTab(next);
    $(`tab-${next}`).focus();
  });
  $("zoom-apply").addEventListener("click", () => plots.zoom(Number($("zoom-from").value), Number($("zoom-to").value)));
  $("zoom-reset").addEventListener("click", () => plots.zoom(null));
  plots.on("zoom", (min, max) => {
    $("zoom-from").value = plots.fmt(min);
    $("zoom-to").value = plots.fmt(max);
  });
  plots.on("cursor", (t) => markPose(t));
}

async function start() {
  wire();
  const hash = new URLSearchParams(location.hash.slice(1));
  let saved = null;
  try { saved = JSON.parse(localStorage.getItem(STORAGE) || "null"); } catch { saved = null; }
  const state = hash.size ? form.paramsToState(hash) : { ...form.DEFAULTS, ...(saved || {}) };
  form.writeState(state);
  if (hash.get("view") === "toppra") selectTab("toppra");
  $("api_key").value = getApiKey();
  const open = await loadRobots();
  if (hash.size && open) {
    if (state.motion === "csv") {
      $("status").textContent = "This link is of an uploaded CSV: choose the file again and press Schedule.";
    } else await schedule();
  }
}

start();
