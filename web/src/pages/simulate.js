// Simulate page: the model moving over the run, with signal, energy and
// constraint-residual plots whose cursor follows the timeline.
import { SceneView } from '../scene.js';
import { TimePlot } from '../plots.js';
import { layout, animate, sceneHooks } from './common.js';

// Signal names with a plot of their own (FORMAT.md, "signals").
export const ENERGY = 'energy';
export const RESIDUAL = 'constraint_residual';

// Plot groups: chosen signals (plot_signals, else every non-reserved signal),
// then energy, then the constraint residual, each only when present.
export function plotGroups(doc) {
  const chosen = doc.plotSignals ?? [...doc.signals.keys()].filter((k) => k !== ENERGY && k !== RESIDUAL);
  const groups = [];
  if (chosen.length) groups.push({ title: 'signals', names: chosen });
  if (doc.signals.has(ENERGY)) groups.push({ title: 'energy', names: [ENERGY] });
  if (doc.signals.has(RESIDUAL)) groups.push({ title: 'constraint residual', names: [RESIDUAL] });
  return groups;
}

export function simulatePage(app, doc) {
  const { scene, side, bottom } = layout(app, doc, `simulation · ${doc.n} samples · t ∈ [${doc.t[0]}, ${doc.t[doc.n - 1]}] s`);
  const view = new SceneView(scene, doc);
  view.addModel();
  view.frame();
  const plots = [];
  const { timeline, hook } = animate(doc, view, bottom, (t) => plots.forEach((p) => p.setTime(t)));
  for (const g of plotGroups(doc)) {
    const units = [...new Set(g.names.map((n) => doc.units[n]).filter(Boolean))];
    plots.push(new TimePlot(side, g.title, doc.t, g.names.map((n) => ({ label: doc.units[n] ? `${n} [${doc.units[n]}]` : n, values: doc.signals.get(n) })), { yLabel: units.join(', '), timeline }));
  }
  plots.forEach((p) => p.setTime(timeline.time));
  return { ...hook, ...sceneHooks(view, hook.setTime), plotCount: () => plots.length };
}
