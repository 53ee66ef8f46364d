// DOM controls of a Timeline: play/pause, scrub slider, speed, loop, time
// readout, and one marker per event above the slider.
import { SPEEDS } from './timeline.js';

// Slider resolution: fine enough that one step is below the sample spacing of
// a 10 000-sample run, coarse enough to stay an integer range.
const SLIDER_STEPS = 100000;

export function buildTimelineUI(parent, timeline) {
  const root = el('div', 'kd-timeline');
  const play = el('button', 'kd-play');
  play.type = 'button';
  const track = el('div', 'kd-track');
  const markers = el('div', 'kd-markers');
  const slider = el('input', 'kd-scrub');
  Object.assign(slider, { type: 'range', min: '0', max: String(SLIDER_STEPS), step: '1', value: '0' });
  slider.setAttribute('aria-label', 'time');
  track.append(markers, slider);
  const speed = el('select', 'kd-speed');
  speed.setAttribute('aria-label', 'speed');
  for (const s of SPEEDS) {
    const o = el('option');
    o.value = String(s);
    o.textContent = `×${s}`;
    if (s === 1) o.selected = true;
    speed.append(o);
  }
  const loopLabel = el('label', 'kd-loop');
  const loop = el('input');
  loop.type = 'checkbox';
  loopLabel.append(loop, document.createTextNode(' loop'));
  const readout = el('span', 'kd-time');
  root.append(play, track, speed, loopLabel, readout);
  parent.append(root);

  const span = timeline.t1 - timeline.t0;
  const frac = (t) => (span > 0 ? (t - timeline.t0) / span : 0);
  for (const e of timeline.events) {
    const m = el('button', `kd-event kd-event-${e.kind.replace(/[^A-Za-z0-9_-]/g, '_')}`);
    m.type = 'button';
    m.style.left = `${100 * frac(e.t)}%`;
    m.title = `${e.name} (${e.kind}) at t = ${e.t} s`;
    m.dataset.t = String(e.t);
    m.dataset.name = e.name;
    m.dataset.kind = e.kind;
    m.addEventListener('click', () => timeline.seek(e.t));
    markers.append(m);
  }

  const refresh = () => {
    play.textContent = timeline.playing ? '❚❚' : '▶';
    play.title = timeline.playing ? 'pause' : 'play';
    slider.value = String(Math.round(frac(timeline.time) * SLIDER_STEPS));
    readout.textContent = `t = ${timeline.time.toFixed(4)} s`;
  };
  play.addEventListener('click', () => {
    if (timeline.playing) timeline.pause(); else timeline.play();
    refresh();
  });
  slider.addEventListener('input', () => {
    timeline.pause();
    timeline.seek(timeline.t0 + (Number(slider.value) / SLIDER_STEPS) * span);
  });
  speed.addEventListener('change', () => timeline.setSpeed(Number(speed.value)));
  loop.addEventListener('change', () => { timeline.loop = loop.checked; });
  timeline.onChange(refresh);
  refresh();
  return { root, refresh };
}

function el(tag, cls) {
  const e = document.createElement(tag);
  if (cls) e.className = cls;
  return e;
}
