// Attitude page: one body per controller side by side, each with its body
// axes against the target frame and its torque vector; error, torque and V
// plots; for a Monte Carlo run, settling time against the largest principal
// moment with the J_max line.
import * as THREE from 'three';
import { SceneView, setPose, axes, mat, arrow, COLORS } from '../scene.js';
import { TimePlot, scatterPlot, color } from '../plots.js';
import { layout, animate, legend } from './common.js';
import { arrowScale } from './impulse.js';

// Distance between neighbouring bodies along x: the body's largest size
// (its diagonal bounds any orientation) plus a gap for the axes.
export function spacing(size) {
  return 1.6 * Math.hypot(...size) + 0.2 * Math.max(...size);
}

// |torque| at every sample of a flat [x0,y0,z0, x1,...] series.
export function norms3(flat) {
  const out = new Float64Array(flat.length / 3);
  for (let i = 0; i < out.length; ++i) out[i] = Math.hypot(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
  return out;
}

const ORIGIN = new Float64Array(3);

export function attitudePage(app, doc) {
  const att = doc.attitude;
  const names = att.controllers.map((c) => c.name);
  const { scene, side, bottom } = layout(app, doc, `attitude · ${names.length} controller(s), left to right: ${names.join(', ')}`);
  const gap = spacing(att.body.size);
  const count = att.controllers.length;
  const view = new SceneView(scene, doc, { extent: gap * Math.max(1, count) * 0.6 });
  const tScale = arrowScale(att.controllers.flatMap((c) => {
    const v = [];
    for (let i = 0; i < doc.n; ++i) v.push([c.torque_N[3 * i], c.torque_N[3 * i + 1], c.torque_N[3 * i + 2]]);
    return v;
  }), Math.max(...att.body.size) * 2.5);
  const items = att.controllers.map((c, k) => {
    const group = new THREE.Group();
    group.name = `controller:${c.name}`;
    group.position.set((k - (count - 1) / 2) * gap, 0, 0);
    const target = new THREE.Group();
    target.matrixAutoUpdate = false;
    setPose(target, att.target, 0, ORIGIN, 0);
    target.add(axes(Math.max(...att.body.size) * 1.1, 0.45));
    const body = new THREE.Group();
    body.matrixAutoUpdate = false;
    body.add(new THREE.Mesh(new THREE.BoxGeometry(...att.body.size), mat(COLORS.body)));
    body.add(axes(Math.max(...att.body.size) * 0.9, 1));
    const torque = arrow([0, 0, 0], [1, 0, 0], COLORS.torque, 1);
    group.add(target, body, torque);
    view.root.add(group);
    return { c, group, body, torque };
  });
  view.frame([0, 0, 0], view.extent);

  const dir = new THREE.Vector3();
  const pose = (i) => {
    for (const { c, body, torque } of items) {
      setPose(body, c.R, 9 * i, ORIGIN, 0);
      dir.set(c.torque_N[3 * i], c.torque_N[3 * i + 1], c.torque_N[3 * i + 2]);
      const len = dir.length() * tScale;
      torque.visible = len > 0;
      if (len > 0) {
        torque.setDirection(dir.normalize());
        torque.setLength(len, Math.min(len * 0.3, 0.3 * tScale + len * 0.2), Math.min(len * 0.15, 0.15 * tScale + len * 0.1));
      }
    }
  };

  const plots = [];
  const { timeline, hook } = animate(doc, view, bottom, (t, i) => { pose(i); plots.forEach((p) => p.setTime(t)); });
  const series = (f) => att.controllers.map((c) => ({ label: c.name, values: f(c) }));
  side.append(legend([...names.map((n, k) => [color(k), n]), [null, '· faded axes: target frame T · purple: torque']]));
  plots.push(new TimePlot(side, 'attitude error', doc.t, series((c) => c.error), { yLabel: 'rad', timeline }));
  plots.push(new TimePlot(side, 'torque |τ|', doc.t, series((c) => norms3(c.torque_N)), { yLabel: 'N·m', timeline }));
  const withV = att.controllers.filter((c) => c.V !== null);
  if (withV.length)
    plots.push(new TimePlot(side, 'Lyapunov function V', doc.t, withV.map((c) => ({ label: c.name, values: c.V })), { timeline }));
  if (att.monteCarlo) scatterPlot(side, att.monteCarlo, names);
  plots.forEach((p) => p.setTime(timeline.time));

  const item = (name) => {
    const it = items.find((x) => x.c.name === name);
    if (!it) throw new Error(`no controller "${name}"`);
    return it;
  };
  const at = (t) => { if (t !== undefined) hook.setTime(t); };
  return {
    ...hook,
    // R_NB of a controller's body as drawn (its group is only translated).
    bodyRotation: (name, t) => {
      at(t);
      const e = item(name).body.matrix.elements;
      return [e[0], e[4], e[8], e[1], e[5], e[9], e[2], e[6], e[10]];
    },
    screenPosition: (name) => { view.render(); return view.screenPosition(item(name).group); },
    controllers: () => names,
    hasScatter: () => att.monteCarlo !== null,
  };
}
