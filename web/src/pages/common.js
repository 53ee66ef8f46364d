// Layout and animation loop shared by the three page kinds.
import { Timeline } from '../timeline.js';
import { buildTimelineUI } from '../timeline_ui.js';
import { sampleIndex, pointAt } from '../model.js';

// Header, scene pane, side pane (plots, tables) and a timeline row.
export function layout(app, doc, subtitle) {
  app.replaceChildren();
  const header = div('kd-header');
  const h = document.createElement('h1');
  h.textContent = doc.title || 'kanedyn';
  const sub = document.createElement('span');
  sub.className = 'kd-subtitle';
  sub.textContent = subtitle;
  header.append(h, sub);
  const main = div('kd-main');
  const scene = div('kd-scene');
  const side = div('kd-side');
  main.append(scene, side);
  const bottom = div('kd-bottom');
  app.append(header, main, bottom);
  return { scene, side, bottom };
}

// Legend of [css colour or null, text] entries; names stay text, never HTML.
export function legend(entries) {
  const box = div('kd-legend');
  for (const [colour, text] of entries) {
    if (colour) {
      const sw = document.createElement('span');
      sw.className = 'kd-swatch';
      sw.style.background = colour;
      box.append(sw);
    }
    box.append(document.createTextNode(`${text} `));
  }
  return box;
}

export function div(cls) {
  const d = document.createElement('div');
  d.className = cls;
  return d;
}

// Drive `view` (a SceneView) from a Timeline over doc.t: pose at the shown
// sample, flash at impacts crossed while playing, render on demand.
// `onTime(t, i)` lets a page update its own parts (plots, arrows).
export function animate(doc, view, bottom, onTime = () => {}) {
  const timeline = new Timeline(doc.t[0], doc.t[doc.n - 1], doc.events);
  if (doc.n > 1) buildTimelineUI(bottom, timeline);
  let dirty = true, frames = 0, last = null;
  const show = (t) => {
    const i = sampleIndex(t, doc.t);
    view.setSample(i);
    onTime(t, i);
    dirty = true;
  };
  timeline.onChange((t, _prev, crossed) => {
    show(t);
    for (const e of crossed)
      if (e.kind === 'impact' && e.point !== null) view.flash(pointAt(doc, e.point, sampleIndex(e.t, doc.t)));
  });
  show(timeline.time);
  const loop = (now) => {
    const dt = last === null ? 0 : (now - last) / 1000;
    last = now;
    timeline.tick(dt);
    if (view.ageFlashes(dt)) dirty = true;
    if (dirty || timeline.playing) {
      view.render();
      frames += 1;
      dirty = false;
    }
    requestAnimationFrame(loop);
  };
  requestAnimationFrame(loop);
  return {
    timeline,
    hook: {
      setTime: (t) => { timeline.pause(); timeline.seek(t); view.render(); },
      time: () => timeline.time,
      sample: () => view.sample,
      play: () => timeline.play(),
      pause: () => timeline.pause(),
      setSpeed: (s) => timeline.setSpeed(s),
      setLoop: (on) => { timeline.loop = on; },
      playing: () => timeline.playing,
      renderedFrames: () => frames,
      events: () => Array.from(bottom.querySelectorAll('.kd-event'), (m) => ({ t: Number(m.dataset.t), name: m.dataset.name, kind: m.dataset.kind })),
      flashes: () => view.flashes.length,
    },
  };
}

// Test hooks reading the scene objects themselves (not the data).
export function sceneHooks(view, setTime) {
  const at = (t) => { if (t !== undefined) setTime(t); };
  const object = (name) => {
    const o = view.pointObjects.get(name) ?? view.bodyObjects.get(name)?.group;
    if (!o) throw new Error(`no point or body "${name}" in the scene`);
    return o;
  };
  return {
    pointPosition: (name, t) => { at(t); return view.worldPosition(object(name)); },
    bodyRotation: (name, t) => {
      at(t);
      const g = object(name);
      g.updateWorldMatrix(true, false);
      const e = g.matrixWorld.elements; // column-major
      return [e[0], e[4], e[8], e[1], e[5], e[9], e[2], e[6], e[10]];
    },
    screenPosition: (name) => { view.render(); return view.screenPosition(object(name)); },
    // Unit vector from the orbit target to the camera (front view: [0, 0, 1]).
    cameraDirection: () => {
      const d = view.camera.position.clone().sub(view.controls.target).normalize();
      return [d.x, d.y, d.z];
    },
  };
}
