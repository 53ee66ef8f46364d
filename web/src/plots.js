// uPlot charts beside the scene, with a time cursor synchronized to the
// timeline (and a click on a chart seeks the timeline).
import uPlot from 'uplot';

const PALETTE = ['#2e86de', '#d63031', '#20a040', '#8e44ad', '#e0701a', '#16a085', '#c0392b', '#2c3e50'];

export function color(i) { return PALETTE[i % PALETTE.length]; }

// Tick labels that stay distinct for tiny ranges (a constraint residual at
// rounding level would otherwise print as "0, 0, 0").
export function tickLabel(v, step) {
  if (v === 0) return '0';
  const a = Math.abs(step || v);
  if (a < 1e-3 || a >= 1e5) {
    // Mantissa digits down to the tick step's decade.
    const digits = Math.floor(Math.log10(Math.abs(v))) - Math.floor(Math.log10(a));
    return v.toExponential(Math.max(0, Math.min(6, digits)));
  }
  return String(Number(v.toPrecision(6)));
}

const yValues = (_u, splits) => splits.map((v) => tickLabel(v, splits.length > 1 ? splits[1] - splits[0] : v));

// Time-series chart: series = [{label, values}] over time `t`.
export class TimePlot {
  constructor(parent, title, t, series, { yLabel = '', timeline = null } = {}) {
    this.box = document.createElement('div');
    this.box.className = 'kd-plot';
    parent.append(this.box);
    const opts = {
      title,
      width: 400,
      height: 180,
      cursor: { drag: { x: true, y: false }, sync: { key: 'kanedyn' } },
      legend: { live: false },
      scales: { x: { time: false } },
      axes: [{ label: 't [s]' }, { label: yLabel, size: 70, values: yValues }],
      series: [{ label: 't' }, ...series.map((s, i) => ({ label: s.label, stroke: color(i), width: 1.5, points: { show: false } }))],
    };
    this.plot = new uPlot(opts, [t, ...series.map((s) => s.values)], this.box);
    this.cursor = document.createElement('div');
    this.cursor.className = 'kd-plot-cursor';
    this.plot.over.append(this.cursor);
    if (timeline) {
      this.plot.over.addEventListener('click', () => {
        const left = this.plot.cursor.left;
        if (left >= 0) timeline.seek(this.plot.posToVal(left, 'x'));
      });
    }
    new ResizeObserver(() => this.fit()).observe(this.box);
  }

  fit() {
    const w = Math.max(200, this.box.clientWidth);
    if (w !== this.plot.width) this.plot.setSize({ width: w, height: 180 });
    if (this.lastT !== undefined) this.setTime(this.lastT);
  }

  setTime(t) {
    this.lastT = t;
    this.cursor.style.left = `${this.plot.valToPos(t, 'x')}px`;
  }
}

// Scatter of Monte Carlo runs: settling time against the largest principal
// moment, one series per controller, with a vertical line at J_max.
export function scatterPlot(parent, mc, controllers) {
  const box = document.createElement('div');
  box.className = 'kd-plot kd-scatter';
  parent.append(box);
  const runs = mc.runs.slice().sort((a, b) => a.J_principal_max - b.J_principal_max);
  const x = runs.map((r) => r.J_principal_max);
  const ys = controllers.map((c) => runs.map((r) => (r.controller === c ? r.settling_time : null)));
  const jMaxLine = (u) => {
    const px = u.valToPos(mc.J_max, 'x', true);
    const ctx = u.ctx;
    ctx.save();
    ctx.strokeStyle = '#555';
    ctx.setLineDash([6, 4]);
    ctx.lineWidth = 1.5 * devicePixelRatio;
    ctx.beginPath();
    ctx.moveTo(px, u.bbox.top);
    ctx.lineTo(px, u.bbox.top + u.bbox.height);
    ctx.stroke();
    ctx.restore();
  };
  const lo = Math.min(...x, mc.J_max), hi = Math.max(...x, mc.J_max);
  const pad = (hi - lo) * 0.05 || Math.abs(hi) * 0.05 || 1;
  return new uPlot({
    title: `settling time vs largest principal moment (dashed: J_max = ${mc.J_max})`,
    width: 400,
    height: 220,
    legend: { live: false },
    scales: { x: { time: false, range: [lo - pad, hi + pad] } },
    axes: [{ label: 'largest principal moment [kg·m²]' }, { label: 'settling time [s]', size: 70, values: yValues }],
    series: [{ label: 'J' }, ...controllers.map((c, i) => ({ label: c, stroke: color(i), fill: color(i), paths: () => null, points: { show: true, size: 7 } }))],
    hooks: { draw: [jMaxLine] },
  }, [x, ...ys], box);
}
