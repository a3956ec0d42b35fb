// The form: its state as a flat object (for the URL and localStorage), the request bodies
// built from it, and the API's errors shown beside the controls they name.

const $ = (id) => document.getElementById(id);

/** The controls whose value is the state (id = state key). */
const SIMPLE = [
  "robot", "motion", "start", "end", "lift", "blend", "law", "csv_length", "csv_angle",
  "cycle_time", "critical", "basis", "payload", "v_limit", "a_limit", "j_limit", "t_limit",
  "period", "decimals", "gridpoints",
];

/** The Adept gate of the paper (docs/model.md section 8): the form's first motion. */
export const DEFAULTS = {
  robot: "default", motion: "pick_place", start: "150, 362.132034, -450, 0",
  end: "362.132034, 150, -450, -180", lift: "25", blend: "", round_trip: "1", law: "septic",
  points: "150,362.132034,-450,0; 150,362.132034,-425,0; 362.132034,150,-425,-180; 362.132034,150,-450,-180",
  csv_length: "mm", csv_angle: "deg", cycle_time: "1", critical: "auto", cp: "", basis: "torque",
  payload: "", v_limit: "", a_limit: "", j_limit: "", t_limit: "", period: "0.004",
  fields: "psi,psi_dot", decimals: "6", gridpoints: "200",
};

// ---- editable tables (waypoints, critical points) -------------------------------------

function addRow(tableId, values, names) {
  const body = $(tableId).tBodies[0];
  const tr = document.createElement("tr");
  const n = body.rows.length + 1;
  const th = document.createElement("th");
  th.scope = "row";
  th.textContent = String(n);
  tr.append(th);
  names.forEach((name, j) => {
    const td = document.createElement("td");
    const input = document.createElement("input");
    input.type = "text";
    input.inputMode = "decimal";
    input.size = 8;
    input.value = values[j] ?? "";
    input.setAttribute("aria-label", `${tableId === "points" ? "Point" : "Critical point"} ${n} ${name}`);
    td.append(input);
    tr.append(td);
  });
  const td = document.createElement("td");
  const rm = document.createElement("button");
  rm.type = "button";
  rm.textContent = "Remove";
  rm.setAttribute("aria-label", `Remove row ${n}`);
  rm.addEventListener("click", () => {
    tr.remove();
    renumber(tableId, names);
    $("form").dispatchEvent(new Event("input"));
  });
  td.append(rm);
  tr.append(td);
  body.append(tr);
}

function renumber(tableId, names) {
  [...$(tableId).tBodies[0].rows].forEach((tr, i) => {
    tr.cells[0].textContent = String(i + 1);
    names.forEach((name, j) => tr.cells[j + 1].firstChild.setAttribute(
      "aria-label", `${tableId === "points" ? "Point" : "Critical point"} ${i + 1} ${name}`));
    tr.cells[names.length + 1].firstChild.setAttribute("aria-label", `Remove row ${i + 1}`);
  });
}

const POINT_NAMES = ["x", "y", "z", "phi"];
const CP_NAMES = ["t/T", "A", "B/T"];

function tableText(tableId) {
  return [...$(tableId).tBodies[0].rows]
    .map((tr) => [...tr.querySelectorAll("input")].map((i) => i.value.trim()).join(","))
    .join("; ");
}

function setTable(tableId, text, names) {
  $(tableId).tBodies[0].replaceChildren();
  for (const row of (text || "").split(";").map((r) => r.trim()).filter(Boolean)) {
    addRow(tableId, row.split(",").map((v) => v.trim()), names);
  }
}

export function setCriticalPoints(points) {
  setTable("cp", points.map((p) => [p.t, p.A, p.B].map((v) => +v.toFixed(6)).join(",")).join("; "), CP_NAMES);
}

export function initTables() {
  $("add-point").addEventListener("click", () => addRow("points", [], POINT_NAMES));
  $("add-cp").addEventListener("click", () => addRow("cp", [], CP_NAMES));
}

// ---- state ----------------------------------------------------------------------------

export function readState() {
  const s = {};
  for (const id of SIMPLE) s[id] = $(id).value.trim();
  s.round_trip = $("round_trip").checked ? "1" : "0";
  s.points = tableText("points");
  s.cp = tableText("cp");
  s.fields = [...document.querySelectorAll('input[name="fields"]:checked')].map((c) => c.value).join(",");
  return s;
}

export function writeState(state) {
  const s = { ...DEFAULTS, ...state };
  for (const id of SIMPLE) {
    const el = $(id);
    if (el.tagName === "SELECT" && ![...el.options].some((o) => o.value === s[id])) {
      if (id !== "robot") continue;
      el.append(new Option(s[id], s[id])); // a profile not (yet) listed: kept, the API judges it
    }
    el.value = s[id];
  }
  $("round_trip").checked = s.round_trip === "1";
  setTable("points", s.points, POINT_NAMES);
  setTable("cp", s.cp, CP_NAMES);
  const fields = new Set(s.fields.split(","));
  for (const c of document.querySelectorAll('input[name="fields"]')) c.checked = fields.has(c.value);
  showMotionFields();
}

/** Show the fields of the chosen motion kind and critical-point mode only. */
export function showMotionFields() {
  const kind = $("motion").value;
  for (const el of document.querySelectorAll("[data-motion]")) {
    el.hidden = !el.dataset.motion.split(" ").includes(kind);
  }
  $("cp-editor").hidden = $("critical").value !== "table";
  const csv = kind === "csv";
  for (const id of ["a_limit", "j_limit", "v_limit", "t_limit"]) $(id).disabled = csv;
  for (const o of $("critical").options) o.disabled = csv && o.value !== "auto";
  if (csv) $("critical").value = "auto";
}

/** The state as URL parameters: only what differs from the defaults. */
export function stateToParams(state) {
  const p = new URLSearchParams();
  for (const [k, v] of Object.entries(state)) if (k in DEFAULTS && v !== DEFAULTS[k]) p.set(k, v);
  return p;
}

export function paramsToState(params) {
  const s = { ...DEFAULTS };
  for (const k of Object.keys(DEFAULTS)) if (params.has(k)) s[k] = params.get(k);
  return s;
}

// ---- request bodies --------------------------------------------------------------------
// Text the page cannot read as numbers is sent as it is: the API is the one validator, and
// its error names the field.

function number(text) {
  const v = Number(text);
  return text !== "" && Number.isFinite(v) ? v : text;
}

function numbers(text) {
  const parts = text.split(/[\s,;]+/).filter(Boolean);
  const values = parts.map(Number);
  return values.every(Number.isFinite) ? values : text;
}

/** One number for all motors, or a list (four). */
function limit(text) {
  const v = numbers(text);
  return Array.isArray(v) && v.length === 1 ? v[0] : v;
}

function rows(text) {
  return text.split(";").map((r) => r.trim()).filter(Boolean).map(numbers);
}

/** The options every operation shares (the schedule body without its input). */
function options(s) {
  const b = {};
  if (s.cycle_time !== "") b.cycle_time = number(s.cycle_time);
  if (s.critical === "table") {
    b.critical_points = rows(s.cp).map((r) => (Array.isArray(r) ? { t: r[0], A: r[1], B: r[2] } : r));
  } else b.critical_points = s.critical === "none" ? [] : s.critical;
  b.basis = s.basis;
  if (s.payload !== "") b.payload = number(s.payload);
  if (s.robot && s.robot !== "default") b.robot = s.robot;
  b.units = { length: "mm", angle: "deg" };
  return b;
}

/** The input of the body: a motion by its points, or (Adept) the fetched trajectory. */
function input(s, adept) {
  if (s.motion === "pick_place") {
    const m = { kind: "pick_place", start: numbers(s.start), end: numbers(s.end) };
    if (s.lift !== "") m.lift = number(s.lift);
    if (s.blend !== "") m.blend = number(s.blend);
    m.round_trip = s.round_trip === "1";
    m.law = s.law;
    return { motion: m };
  }
  if (s.motion === "waypoints") {
    const m = { kind: "waypoints", points: rows(s.points) };
    if (s.blend !== "") m.blend = limit(s.blend);
    m.law = s.law;
    return { motion: m };
  }
  return { trajectory: adept.trajectory };
}

/** The `POST /v1/schedule` body of the form (`adept`: the fetched cycle, when chosen). */
export function scheduleBody(s, adept) {
  const b = { ...input(s, adept), ...options(s) };
  const limits = {};
  for (const [key, id] of [["velocity", "v_limit"], ["acceleration", "a_limit"], ["jerk", "j_limit"], ["torque", "t_limit"]]) {
    if (s[id] !== "") limits[key] = limit(s[id]);
  }
  if (Object.keys(limits).length) b.axis_limits = limits;
  return b;
}

/** The schedule body with the cam table's `output`. */
export function output(s) {
  const o = { period: number(s.period), fields: s.fields ? s.fields.split(",") : [] };
  if (s.decimals !== "") o.decimals = number(s.decimals);
  return o;
}

/** The query of a text/csv body: units and options as the API's CSV conventions name them. */
export function csvQuery(s) {
  const q = { length_unit: s.csv_length, angle_unit: s.csv_angle, basis: s.basis };
  if (s.cycle_time !== "") q.cycle_time = s.cycle_time;
  if (s.payload !== "") q.payload = s.payload;
  if (s.robot && s.robot !== "default") q.robot = s.robot;
  return q;
}

/** The `POST /v1/compare/toppra` body: the schedule's options, limits in its units
 * (velocity_limit rad/s: the page's deg/s converted; torque_limit N*m). `schedule`: the
 * answer, whose unscheduled poses are the trajectory when the input was a CSV. */
export function compareBody(s, adept, schedule) {
  const b = s.motion === "csv"
    ? { trajectory: { times: schedule.times_original, poses: schedule.trajectory.poses },
        ...options(s), units: schedule.units }
    : { ...input(s, adept), ...options(s) };
  if (s.motion === "csv") delete b.cycle_time; // the answer's grid is already at T
  if (s.gridpoints !== "") b.gridpoints = number(s.gridpoints);
  const deg = Math.PI / 180;
  if (s.motion === "csv") return b; // the limits are not options of a CSV body: not used
  if (s.v_limit !== "") {
    const v = limit(s.v_limit);
    b.velocity_limit = typeof v === "number" ? v * deg : Array.isArray(v) ? v.map((x) => x * deg) : v;
  }
  if (s.t_limit !== "") b.torque_limit = limit(s.t_limit);
  return b;
}

// ---- errors beside their controls --------------------------------------------------------

const FIELD_CONTROLS = {
  "motion.start": "start", "motion.end": "end", "motion.lift": "lift", "motion.end_lift": "lift",
  "motion.blend": "blend", "motion.law": "law", "motion.round_trip": "round_trip",
  "motion.points": "points", cycle_time: "cycle_time", frequency: "cycle_time",
  critical_points: "critical", basis: "basis", payload: "payload", robot: "robot",
  "axis_limits.velocity": "v_limit", "axis_limits.acceleration": "a_limit",
  "axis_limits.jerk": "j_limit", "axis_limits.torque": "t_limit", velocity_limit: "v_limit",
  torque_limit: "t_limit", gridpoints: "gridpoints", "output.period": "period",
  "output.samples": "period", "output.fields": "fields", "output.decimals": "decimals",
  units: "csv_length", body: "csv_file", "X-API-Key": "api_key",
};

/** The control an error's field names (the longest known prefix), or null. */
export function controlOf(field, motion) {
  if (!field) return null;
  let f = field;
  while (f) {
    if (FIELD_CONTROLS[f]) return FIELD_CONTROLS[f];
    if (f.startsWith("robot.")) return "robot";
    f = f.includes(".") ? f.slice(0, f.lastIndexOf(".")) : "";
  }
  if (field.startsWith("trajectory")) return motion === "csv" ? "csv_file" : "motion";
  if (field.startsWith("motion")) return "motion";
  return null;
}

export function clearErrors() {
  for (const el of document.querySelectorAll("[aria-invalid]")) {
    el.removeAttribute("aria-invalid");
    const ids = (el.getAttribute("aria-describedby") || "").split(" ").filter((i) => !i.endsWith("-error"));
    if (ids.length) el.setAttribute("aria-describedby", ids.join(" "));
    else el.removeAttribute("aria-describedby");
  }
  for (const el of document.querySelectorAll(".error.dynamic")) el.remove();
  for (const el of document.querySelectorAll(".error")) {
    el.hidden = true;
    el.textContent = "";
  }
}

/** The element an error is shown in, beside `control` (created after it when missing). */
function errorBox(control) {
  const id = `${control.id || control.name}-error`;
  let box = document.getElementById(id);
  if (!box) {
    box = document.createElement("p");
    box.id = id;
    box.className = "error dynamic";
    const field = control.closest("table, .field, [role=group]") || control;
    field.after(box);
  }
  return box;
}

function markInvalid(control, text) {
  const box = errorBox(control);
  box.textContent = box.textContent ? `${box.textContent} ${text}` : text;
  box.hidden = false;
  control.setAttribute("aria-invalid", "true");
  const ids = new Set((control.getAttribute("aria-describedby") || "").split(" ").filter(Boolean));
  ids.add(box.id);
  control.setAttribute("aria-describedby", [...ids].join(" "));
}

/** Show an ApiError beside the control(s) it names; unnamed ones in `fallback` (an id). */
export function showError(error, motion, fallback = "form-error") {
  const shown = [];
  const place = (field, index, text) => {
    let id = controlOf(field, motion);
    let control = id && document.getElementById(id);
    if (id === "points" || id === "critical") {
      const table = $(id === "points" ? "points" : "cp");
      const row = index !== null && index !== undefined ? table.tBodies[0].rows[index] : null;
      // the cell itself when the path names it: critical_points[0].A
      const column = ["t", "A", "B"].indexOf((/\]\.(\w+)$/.exec(error.detail.path || "") || [])[1]);
      if (row && !table.closest("[hidden]")) control = row.querySelectorAll("input")[Math.max(column, 0)];
      else if (id === "points") control = table;
    }
    if (id === "fields") control = document.querySelector('input[name="fields"]');
    if (!control || control.closest("[hidden]")) return false;
    markInvalid(control, text);
    shown.push(control);
    return true;
  };
  const main = error.describe();
  const field = error.field ?? (error.status === 401 ? "X-API-Key" : null);
  if (!place(field, error.index, main)) {
    const box = $(fallback);
    box.textContent = main;
    box.hidden = false;
  }
  for (const e of error.detail.errors || []) { // every field of a validation error
    if (e.path !== error.field) place(e.path, null, `${e.path}: ${e.msg}`);
  }
  if (shown.length) shown[0].focus({ preventScroll: false });
  return shown;
}
