// What is not a time plot: the top view (to scale) and the side view of the path (SVG), the
// peak tables, the limit report and the TOPP-RA table, all from the API's answers.

import { COLORS, MOTORS, fmt } from "./plots.js";

const SVG = "http://www.w3.org/2000/svg";

function el(tag, attrs = {}, text) {
  const e = document.createElementNS(SVG, tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, String(v));
  if (text !== undefined) e.textContent = text;
  return e;
}

function html(tag, attrs = {}, text) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, String(v));
  if (text !== undefined) e.textContent = text;
  return e;
}

/** About `n` round tick values over [lo, hi]. */
function ticks(lo, hi, n = 5) {
  const span = hi - lo || 1;
  const raw = span / n;
  const mag = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 5, 10].map((f) => f * mag).find((s) => s >= raw);
  const out = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) out.push(+v.toFixed(10));
  return out;
}

/** An x-y line drawing of `path` [[x, y]] with labelled axes (`equal`: one scale for both);
 * answers the function that moves its two cursor marks. */
function drawPath(box, path, { xLabel, yLabel, title, equal }) {
  const W = 420;
  const H = 300;
  const pad = { l: 56, r: 12, t: 12, b: 40 };
  const xs = path.map((p) => p[0]);
  const ys = path.map((p) => p[1]);
  let [x0, x1, y0, y1] = [Math.min(...xs), Math.max(...xs), Math.min(...ys), Math.max(...ys)];
  const mx = 0.06 * Math.max(x1 - x0, equal ? y1 - y0 : 0, 1);
  const my = equal ? mx : 0.15 * Math.max(y1 - y0, 1);
  [x0, x1, y0, y1] = [x0 - mx, x1 + mx, y0 - my, y1 + my];
  let sx = (W - pad.l - pad.r) / (x1 - x0);
  let sy = (H - pad.t - pad.b) / (y1 - y0);
  if (equal) sx = sy = Math.min(sx, sy);
  const cx = (pad.l + W - pad.r) / 2 - (sx * (x0 + x1)) / 2;
  const cy = (pad.t + H - pad.b) / 2 + (sy * (y0 + y1)) / 2;
  const X = (x) => cx + sx * x;
  const Y = (y) => cy - sy * y;
  const svg = el("svg", { viewBox: `0 0 ${W} ${H}`, role: "img", "aria-label": title });
  svg.append(el("title", {}, title));
  const lx0 = (pad.l - cx) / sx;
  const lx1 = (W - pad.r - cx) / sx;
  const ly0 = (cy - (H - pad.b)) / sy;
  const ly1 = (cy - pad.t) / sy;
  for (const t of ticks(lx0, lx1)) {
    svg.append(el("line", { x1: X(t), x2: X(t), y1: pad.t, y2: H - pad.b, class: "grid" }));
    svg.append(el("text", { x: X(t), y: H - pad.b + 14, "text-anchor": "middle" }, fmt(t, 3)));
  }
  for (const t of ticks(ly0, ly1)) {
    svg.append(el("line", { x1: pad.l, x2: W - pad.r, y1: Y(t), y2: Y(t), class: "grid" }));
    svg.append(el("text", { x: pad.l - 4, y: Y(t) + 4, "text-anchor": "end" }, fmt(t, 3)));
  }
  svg.append(el("text", { x: (pad.l + W - pad.r) / 2, y: H - 6, "text-anchor": "middle" }, xLabel));
  svg.append(el("text", { x: 12, y: (pad.t + H - pad.b) / 2, transform: `rotate(-90 12 ${(pad.t + H - pad.b) / 2})`, "text-anchor": "middle" }, yLabel));
  const points = path.map((p) => `${X(p[0]).toFixed(2)},${Y(p[1]).toFixed(2)}`).join(" ");
  svg.append(el("polyline", { points, class: "path" }));
  const [first, last] = [path[0], path[path.length - 1]];
  svg.append(el("circle", { cx: X(first[0]), cy: Y(first[1]), r: 5, class: "start" }));
  svg.append(el("text", { x: X(first[0]) + 8, y: Y(first[1]) - 6, class: "mark" }, "start"));
  if (Math.hypot(last[0] - first[0], last[1] - first[1]) > 1e-6 * (x1 - x0)) {
    svg.append(el("rect", { x: X(last[0]) - 4, y: Y(last[1]) - 4, width: 8, height: 8, class: "end" }));
    svg.append(el("text", { x: X(last[0]) + 8, y: Y(last[1]) + 14, class: "mark" }, "end"));
  }
  const orig = el("circle", { r: 6, class: "cursor original", visibility: "hidden" });
  const sched = el("circle", { r: 4.5, class: "cursor scheduled", visibility: "hidden" });
  svg.append(orig, sched);
  box.replaceChildren(svg);
  return (pOrig, pSched) => {
    for (const [c, p] of [[orig, pOrig], [sched, pSched]]) {
      if (!p) c.setAttribute("visibility", "hidden");
      else {
        c.setAttribute("cx", X(p[0]));
        c.setAttribute("cy", Y(p[1]));
        c.setAttribute("visibility", "visible");
      }
    }
  };
}

/** The index of the last sample at or before `t` in ascending `times`. */
function sampleAt(times, t) {
  let [lo, hi] = [0, times.length - 1];
  if (t <= times[0]) return 0;
  if (t >= times[hi]) return hi;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (times[mid] <= t) lo = mid;
    else hi = mid;
  }
  return lo;
}

/** The top view (x, y) and the side view (z over the horizontal length along the path);
 * answers the function that marks the pose at time t, unscheduled and scheduled. */
export function drawViews(answer) {
  const poses = answer.trajectory.poses;
  const L = answer.units.length;
  const top = poses.map((p) => [p[0], p[1]]);
  const along = [0];
  for (let k = 1; k < poses.length; k++) {
    along.push(along[k - 1] + Math.hypot(poses[k][0] - poses[k - 1][0], poses[k][1] - poses[k - 1][1]));
  }
  const side = poses.map((p, k) => [along[k], p[2]]);
  const markTop = drawPath(document.querySelector("#top-view .svg"), top, {
    xLabel: `x (${L})`, yLabel: `y (${L})`, title: "Top view of the path: y against x", equal: true,
  });
  const markSide = drawPath(document.querySelector("#side-view .svg"), side, {
    xLabel: `horizontal length along the path (${L})`, yLabel: `z (${L})`,
    title: "Side view of the path: z against the horizontal length along it",
  });
  const [tOrig, tSched] = [answer.times_original, answer.times];
  return (t) => {
    const [i, j] = [sampleAt(tOrig, t), sampleAt(tSched, t)];
    markTop(top[i], top[j]);
    markSide(side[i], side[j]);
  };
}

// ---- tables ----------------------------------------------------------------------------

/** A peaks table: rows 1L..2R, columns original, scheduled, reduction (1 - s/o per motor),
 * the answer's overall reduction below. */
export function peaksTable(box, caption, stats, unit) {
  if (!stats) {
    box.replaceChildren(html("p", { class: "note" }, `${caption}: not in the answer (the torques are computed with basis torque only).`));
    return;
  }
  const table = html("table", { class: "peaks", id: caption.toLowerCase().replace(/\s+/g, "-") });
  table.append(html("caption", {}, caption));
  const head = html("tr");
  for (const name of ["motor", "original", "scheduled", "reduction"]) head.append(html("th", { scope: "col" }, name));
  table.appendChild(html("thead")).append(head);
  const body = table.appendChild(html("tbody"));
  MOTORS.forEach((m, i) => {
    const tr = body.appendChild(html("tr"));
    const th = tr.appendChild(html("th", { scope: "row" }, m));
    th.prepend(html("span", { class: "swatch", "aria-hidden": "true" }));
    th.firstChild.style.background = COLORS[i];
    const [o, s] = [stats.original[i], stats.scheduled[i]];
    tr.append(html("td", {}, fmt(o)), html("td", {}, fmt(s)), html("td", {}, pct(1 - s / o)));
  });
  const foot = table.appendChild(html("tfoot")).appendChild(html("tr"));
  foot.append(html("th", { scope: "row", colspan: 3 }, "overall reduction (largest peak)"), html("td", {}, pct(stats.reduction)));
  box.replaceChildren(table, html("p", { class: "note" }, `Peaks of |value| in ${unit}; reduction per motor = 1 − scheduled/original.`));
}

function pct(r) {
  return Number.isFinite(r) ? `${(100 * r).toFixed(1)} %` : "--";
}

const QUANTITIES = {
  velocity: ["Velocity", "/s"], acceleration: ["Acceleration", "/s²"], jerk: ["Jerk", "/s³"], torque: ["Torque", ""],
};

/** Unit of an axis_limits quantity. */
export function limitUnit(quantity, angle) {
  return quantity === "torque" ? "N·m" : `${angle}${QUANTITIES[quantity][1]}`;
}

/** Every exceedance of `axis_limits` in words; the list of {quantity, which, time, motor}. */
export function limitReport(answer) {
  const list = document.getElementById("exceedances");
  const found = [];
  list.replaceChildren();
  const checks = answer.axis_limits;
  document.getElementById("limit-report").hidden = !checks;
  if (!checks) return found;
  for (const which of ["original", "scheduled"]) {
    for (const [q, c] of Object.entries(checks[which])) {
      if (!c.limit) continue;
      const unit = limitUnit(q, answer.units.angle);
      const e = c.first_exceedance;
      const peak = Math.max(...c.peak);
      let text;
      if (c.ok) text = `${QUANTITIES[q][0]}, ${which}: within the limit (peak ${fmt(peak)} ${unit}).`;
      else {
        const m = MOTORS.indexOf(e.motor);
        text = `${QUANTITIES[q][0]}, ${which}: motor ${e.motor} first exceeds its limit of ${fmt(c.limit[m])} ${unit} at t = ${e.time.toFixed(4)} s (its peak ${fmt(c.peak[m])} ${unit}).`;
        found.push({ quantity: q, which, time: e.time, motor: e.motor });
      }
      list.append(html("li", { class: c.ok ? "ok" : "over", "data-quantity": q, "data-which": which }, text));
    }
  }
  return found;
}

export const METHOD_LABELS = {
  ct_auto: "C_t, automatic points", ct_given: "C_t, given points",
  toppra_fixed_duration: "TOPP-RA at the cycle time", min_peak_bound: "lowest peak at T (bound)",
  toppra_time_optimal: "TOPP-RA time-optimal",
};

/** The comparison's methods: status, duration, dense peak torque per motor, limits kept. */
export function toppraTable(box, cmp) {
  const table = html("table", { class: "peaks", id: "toppra-comparison" });
  table.append(html("caption", {}, "TOPP-RA comparison"));
  const head = html("tr");
  for (const name of ["method", "status", "duration (s)", ...MOTORS.map((m) => `peak ${m} (N·m)`), "within limits"]) {
    head.append(html("th", { scope: "col" }, name));
  }
  table.appendChild(html("thead")).append(head);
  const body = table.appendChild(html("tbody"));
  for (const [name, m] of Object.entries(cmp.methods)) {
    const tr = body.appendChild(html("tr", { "data-method": name }));
    tr.append(html("th", { scope: "row", title: m.message }, METHOD_LABELS[name] || name));
    tr.append(html("td", {}, m.status), html("td", {}, m.duration == null ? "--" : m.duration.toFixed(4)));
    for (let i = 0; i < 4; i++) tr.append(html("td", {}, m.peak_torque_dense ? fmt(m.peak_torque_dense[i]) : "--"));
    tr.append(html("td", {}, m.within_limits == null ? "--" : m.within_limits ? "yes" : "no"));
  }
  const note = `Limits: torque ${cmp.torque_limit.map((v) => fmt(v)).join(", ")} N·m, speed ${cmp.velocity_limit.map((v) => fmt(v)).join(", ")} rad/s; bound on the peak torque at T: ${fmt(cmp.methods.min_peak_bound?.value)} N·m.`;
  box.replaceChildren(table, html("p", { class: "note" }, note));
}
