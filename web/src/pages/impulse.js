// Impulse page: the configuration at the instant of impact, velocity arrows
// of every point before and after, impulse vectors at the contacts, and the
// table of speeds, impulses and energy.
import { SceneView, arrow, COLORS } from '../scene.js';
import { layout, animate, sceneHooks, legend } from './common.js';
import { pointAt } from '../model.js';

// Arrow lengths: the largest vector of a kind is drawn 0.4 of the scene size,
// so arrows are readable whatever the units' magnitudes.
export function arrowScale(vectors, extent) {
  const m = Math.max(0, ...vectors.map((v) => Math.hypot(...v)));
  return m > 0 ? (0.4 * extent) / m : 1;
}

export function impulsePage(app, doc) {
  const { scene, side, bottom } = layout(app, doc, `impulse at t = ${doc.t[0]} s`);
  const view = new SceneView(scene, doc);
  view.addModel();
  view.frame();
  const { hook } = animate(doc, view, bottom);
  const imp = doc.impulse;
  const vs = [...imp.velocities.values()];
  const vScale = arrowScale(vs.flatMap((v) => [v.before, v.after]), view.extent);
  const pScale = arrowScale(imp.impulses.map((c) => c.P_N), view.extent);
  for (const [name, v] of imp.velocities) {
    const p = pointAt(doc, name, 0);
    view.root.add(arrow(p, v.before, COLORS.before, vScale), arrow(p, v.after, COLORS.after, vScale));
  }
  for (const c of imp.impulses) view.root.add(arrow(pointAt(doc, c.point, 0), c.P_N, COLORS.impulse, pScale));
  for (const c of imp.impulses) view.flash(pointAt(doc, c.point, 0));

  const css = (c) => `#${c.toString(16).padStart(6, '0')}`;
  side.append(legend([[css(COLORS.before), 'velocity before'], [css(COLORS.after), 'velocity after'], [css(COLORS.impulse), 'impulse']]));
  side.append(table('generalized speeds', ['speed', 'before', 'after', 'jump'],
    imp.speeds.map((s) => [s.name, fmt(s.before), fmt(s.after), fmt(s.after - s.before)])));
  side.append(table('impulses at the contacts (N components)', ['contact', 'point', 'P_x', 'P_y', 'P_z', '|P|'],
    imp.impulses.map((c) => [c.name, c.point, ...c.P_N.map(fmt), fmt(Math.hypot(...c.P_N))])));
  const dE = imp.energy.after - imp.energy.before;
  side.append(table('kinetic energy', ['before', 'after', 'change', 'ratio'],
    [[fmt(imp.energy.before), fmt(imp.energy.after), fmt(dE), imp.energy.before !== 0 ? fmt(imp.energy.after / imp.energy.before) : '—']]));
  return { ...hook, ...sceneHooks(view, hook.setTime), arrowCount: () => 2 * imp.velocities.size + imp.impulses.length };
}

function fmt(x) {
  return Number.isInteger(x) ? String(x) : x.toPrecision(6);
}

function table(caption, head, rows) {
  const t = document.createElement('table');
  t.className = 'kd-table';
  const c = document.createElement('caption');
  c.textContent = caption;
  t.append(c);
  const tr = document.createElement('tr');
  for (const h of head) { const th = document.createElement('th'); th.textContent = h; tr.append(th); }
  t.append(tr);
  for (const r of rows) {
    const row = document.createElement('tr');
    for (const v of r) { const td = document.createElement('td'); td.textContent = v; row.append(td); }
    t.append(row);
  }
  return t;
}
