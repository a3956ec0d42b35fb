// Interactive time plots (uPlot): one chart per quantity, created once and updated in place,
// every x axis linked (cursor, zoom), limits and exceedances drawn where the API puts them.

import uPlot from "./vendor/uplot/uPlot.esm.js";

export const MOTORS = ["1L", "1R", "2L", "2R"];
/** Okabe-Ito: told apart with the common colour-vision deficiencies. */
export const COLORS = ["#0072B2", "#D55E00", "#009E73", "#CC79A7"];
const DASH_ORIGINAL = [7, 4];
const SYNC_KEY = "pmc-time";

const charts = new Map(); // id -> uPlot (every linked time chart)
let zooming = false;
const listeners = { cursor: [], zoom: [] };

export function on(event, fn) {
  listeners[event].push(fn);
}

/** A number with about 4 significant digits (legend and labels). */
export function fmt(v, digits = 4) {
  if (v === null || v === undefined || !Number.isFinite(v)) return "--";
  if (v === 0) return "0";
  const d = Math.max(0, digits - 1 - Math.floor(Math.log10(Math.abs(v))));
  return v.toFixed(Math.min(d, 8));
}

/** The value of series `si` at the cursor's x: interpolated between its own samples where
 * the joined x grid has none of them (original and scheduled have different grids). */
function valueAt(u, si, i) {
  const xs = u.data[0];
  const ys = u.data[si];
  if (ys[i] !== undefined && ys[i] !== null) return ys[i];
  let a = i - 1;
  let b = i + 1;
  while (a >= 0 && (ys[a] === undefined || ys[a] === null)) a--;
  while (b < ys.length && (ys[b] === undefined || ys[b] === null)) b++;
  if (a < 0 || b >= ys.length) return null;
  return ys[a] + ((ys[b] - ys[a]) * (xs[i] - xs[a])) / (xs[b] - xs[a]);
}

function legendValue(u, v, si, i) {
  return i === null || i === undefined ? "--" : fmt(valueAt(u, si, i));
}

/** Each motor's name at its scheduled series' largest |value| in view: a label on the
 * line itself, so that no motor is told by its colour alone. */
function drawPeakLabels(u, px) {
  const { ctx } = u;
  const [lo, hi] = [u.scales.x.min, u.scales.x.max];
  const xs = u.data[0];
  u.series.forEach((s, si) => {
    if (si === 0 || !s.show || !/^\S+ scheduled$/.test(s.label)) return;
    const ys = u.data[si];
    let best = -1;
    for (let i = 0; i < xs.length; i++) {
      if (xs[i] < lo || xs[i] > hi || ys[i] === undefined || ys[i] === null) continue;
      if (best < 0 || Math.abs(ys[i]) > Math.abs(ys[best])) best = i;
    }
    if (best < 0) return;
    const text = s.label.split(" ")[0];
    const w = ctx.measureText(text).width;
    const { left, top, width, height } = u.bbox; // kept inside the plot area
    const y0 = u.valToPos(ys[best], "y", true) + (ys[best] >= 0 ? -6 * px : 14 * px);
    const y = Math.min(Math.max(y0, top + 12 * px), top + height - 3 * px);
    const x = Math.min(Math.max(u.valToPos(xs[best], "x", true), left + 2 * px), left + width - w - 3 * px);
    ctx.fillStyle = "rgba(255,255,255,0.85)";
    ctx.fillRect(x - 2 * px, y - 10 * px, w + 4 * px, 12 * px);
    ctx.fillStyle = s._stroke || s.stroke(u, si);
    ctx.fillText(text, x, y);
  });
}

function drawOverlay(u) {
  const o = u.pmc;
  if (!o) return;
  const { ctx, bbox } = u;
  const px = uPlot.pxRatio;
  ctx.save();
  ctx.beginPath();
  ctx.rect(bbox.left, bbox.top, bbox.width, bbox.height);
  ctx.clip();
  ctx.lineWidth = px;
  ctx.font = `bold ${11 * px}px system-ui, sans-serif`;
  drawPeakLabels(u, px);
  ctx.font = `${11 * px}px system-ui, sans-serif`;
  for (const h of o.hlines) {
    const y = u.valToPos(h.y, "y", true);
    ctx.strokeStyle = "#555";
    ctx.setLineDash([2 * px, 3 * px]);
    ctx.beginPath();
    ctx.moveTo(bbox.left, y);
    ctx.lineTo(bbox.left + bbox.width, y);
    ctx.stroke();
    ctx.fillStyle = "#333";
    ctx.fillText(h.label, bbox.left + 4 * px, y - 3 * px);
  }
  ctx.setLineDash([]);
  o.vlines.forEach((v, k) => {
    const x = u.valToPos(v.t, "x", true);
    ctx.strokeStyle = "#b00020";
    ctx.lineWidth = 2 * px;
    ctx.beginPath();
    ctx.moveTo(x, bbox.top);
    ctx.lineTo(x, bbox.top + bbox.height);
    ctx.stroke();
    ctx.fillStyle = "#b00020";
    ctx.fillText(`▼ ${v.label}`, x + 3 * px, bbox.top + (12 + 13 * k) * px);
  });
  ctx.restore();
}

function propagateZoom(u, key) {
  if (key !== "x") return;
  u.root.dataset.xRange = `${u.scales.x.min} ${u.scales.x.max}`; // what it shows (for tests)
  if (zooming) return;
  zooming = true;
  const { min, max } = u.scales.x;
  for (const other of charts.values()) if (other !== u) other.setScale("x", { min, max });
  zooming = false;
  for (const fn of listeners.zoom) fn(min, max);
}

function cursorMoved(u) {
  const left = u.cursor.left;
  if (left === undefined || left < 0) return;
  const t = u.posToVal(left, "x");
  for (const fn of listeners.cursor) fn(t);
}

function size(el) {
  return { width: Math.max(300, Math.floor(el.clientWidth || 600)), height: 230 };
}

/**
 * A linked time chart in `figure` (created on first use): `series` [{label, stroke, dash,
 * width, points}] after the x series, `unit` the y axis label.
 */
export function timeChart(id, figure, { unit, series }) {
  let u = charts.get(id);
  if (u) return u;
  const box = figure.querySelector(".chart");
  const opts = {
    ...size(box),
    cursor: { sync: { key: SYNC_KEY }, drag: { x: true, y: false, setScale: true } },
    scales: { x: { time: false } },
    axes: [{ label: "t (s)" }, { label: unit, size: 72 }],
    series: [
      { label: "t (s)", value: (self, v) => fmt(v) },
      ...series.map((s) => ({
        label: s.label,
        stroke: s.stroke,
        dash: s.dash,
        width: s.width ?? 1.5,
        value: legendValue,
        ...(s.points ? { paths: () => null, points: { show: true, size: 10, width: 2, stroke: s.stroke, fill: "#fff" } } : {}),
      })),
    ],
    legend: { live: true },
    hooks: { setScale: [propagateZoom], draw: [drawOverlay], setCursor: [cursorMoved] },
  };
  u = new uPlot(opts, [[], ...series.map(() => [])], box);
  u.pmc = { hlines: [], vlines: [] };
  charts.set(id, u);
  u.pmcResize = new ResizeObserver(() => u.setSize(size(box)));
  u.pmcResize.observe(box);
  return u;
}

/** Remove a chart (its set of series changed): no longer linked, resized or drawn. */
export function destroy(id) {
  const u = charts.get(id);
  if (!u) return;
  u.pmcResize.disconnect();
  u.destroy();
  charts.delete(id);
}

/** New data (and overlay) for a chart: redrawn in place, the whole x range shown. */
export function update(u, data, overlay = {}) {
  u.pmc = { hlines: overlay.hlines || [], vlines: overlay.vlines || [] };
  u.setData(data, true);
}

/** Original and scheduled motor signals on one x grid (each at its own samples). */
export function joined(tOrig, orig, tSched, sched) {
  const cols = (rows) => MOTORS.map((_, m) => rows.map((r) => r[m]));
  return uPlot.join([[tOrig, ...cols(orig)], [tSched, ...cols(sched)]]);
}

/** Several methods' signals (`[times, values]` each) on one x grid. */
export function joinMany(tables) {
  return uPlot.join(tables.map(([t, v]) => [t, v]));
}

/** The series of a motor chart: 1L..2R original (dashed), then scheduled (solid). */
export function motorSeries() {
  return [
    ...MOTORS.map((m, i) => ({ label: `${m} original`, stroke: COLORS[i], dash: DASH_ORIGINAL, width: 1.25 })),
    ...MOTORS.map((m, i) => ({ label: `${m} scheduled`, stroke: COLORS[i], width: 2 })),
  ];
}

/** Show or hide series by a predicate on their labels, in every chart. */
export function showSeries(visible) {
  for (const u of charts.values()) {
    u.series.forEach((s, i) => {
      if (i > 0 && s.show !== visible(s.label)) u.setSeries(i, { show: visible(s.label) });
    });
  }
}

/** Zoom every linked chart to [min, max] (null: the whole range). */
export function zoom(min, max) {
  const first = charts.values().next().value;
  if (!first) return;
  if (min === null) {
    const xs = first.data[0];
    [min, max] = [xs[0], xs[xs.length - 1]];
  }
  first.setScale("x", { min, max });
}
