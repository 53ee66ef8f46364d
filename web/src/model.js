// Data model of a kanedyn view document (web/FORMAT.md): validation and a
// normalized, typed-array form the page draws from. Pure: no DOM, no three.js.
// The page never recomputes kinematics; the only conversion done here is a
// change of representation (unit quaternion -> rotation matrix).

export const FORMAT_NAME = 'kanedyn-view';
export const FORMAT_VERSION = 1;
export const KINDS = ['simulate', 'impulse', 'attitude'];

// |q| may differ from 1 by float rounding of a normalized quaternion written
// with 17 significant digits; anything beyond 1e-9 means the writer did not
// normalize, and silently normalizing would hide a kinematics bug.
const QUATERNION_NORM_TOL = 1e-9;

export class FormatError extends Error {
  constructor(path, message) {
    super(`${path}: ${message}`);
    this.name = 'FormatError';
    this.path = path;
  }
}

const isObj = (v) => v !== null && typeof v === 'object' && !Array.isArray(v);

function need(cond, path, msg) {
  if (!cond) throw new FormatError(path, msg);
}

function str(v, path) {
  need(typeof v === 'string' && v.length > 0, path, 'expected a non-empty string');
  return v;
}

function num(v, path) {
  need(typeof v === 'number' && Number.isFinite(v), path, 'expected a finite number');
  return v;
}

function optBool(v, path, dflt) {
  if (v === undefined) return dflt;
  need(typeof v === 'boolean', path, 'expected true or false');
  return v;
}

// A flat numeric array of exactly `len` finite numbers, as Float64Array.
export function numbers(v, path, len) {
  need(Array.isArray(v), path, 'expected an array of numbers');
  if (len !== undefined)
    need(v.length === len, path, `expected ${len} numbers, got ${v.length}`);
  const out = new Float64Array(v.length);
  for (let i = 0; i < v.length; ++i) {
    const x = v[i];
    if (typeof x !== 'number' || !Number.isFinite(x))
      throw new FormatError(`${path}[${i}]`, 'expected a finite number');
    out[i] = x;
  }
  return out;
}

function vec3(v, path) {
  return Array.from(numbers(v, path, 3));
}

// Row-major R_NB (maps B components to N components) of unit quaternion
// q_NB = [w, x, y, z] (scalar first).
export function rotationFromQuaternion(w, x, y, z, out = new Array(9), o = 0) {
  out[o + 0] = 1 - 2 * (y * y + z * z);
  out[o + 1] = 2 * (x * y - w * z);
  out[o + 2] = 2 * (x * z + w * y);
  out[o + 3] = 2 * (x * y + w * z);
  out[o + 4] = 1 - 2 * (x * x + z * z);
  out[o + 5] = 2 * (y * z - w * x);
  out[o + 6] = 2 * (x * z - w * y);
  out[o + 7] = 2 * (y * z + w * x);
  out[o + 8] = 1 - 2 * (x * x + y * y);
  return out;
}

// Orientation series at `n` samples from either R_NB (9n) or q_NB (4n).
function orientation(v, path, n) {
  need(isObj(v), path, 'expected an object with R_NB or q_NB');
  const hasR = v.R_NB !== undefined;
  const hasQ = v.q_NB !== undefined;
  need(hasR !== hasQ, path, 'give exactly one of R_NB (row-major, 9 per sample) or q_NB ([w,x,y,z], 4 per sample)');
  if (hasR) return numbers(v.R_NB, `${path}.R_NB`, 9 * n);
  const q = numbers(v.q_NB, `${path}.q_NB`, 4 * n);
  const R = new Float64Array(9 * n);
  for (let i = 0; i < n; ++i) {
    const [w, x, y, z] = q.subarray(4 * i, 4 * i + 4);
    const norm = Math.hypot(w, x, y, z);
    need(Math.abs(norm - 1) <= QUATERNION_NORM_TOL, `${path}.q_NB[${4 * i}..${4 * i + 3}]`,
      `quaternion norm is ${norm}, expected 1`);
    rotationFromQuaternion(w, x, y, z, R, 9 * i);
  }
  return R;
}

function timeAxis(v, path) {
  const t = numbers(v, path);
  need(t.length >= 1, path, 'expected at least one sample');
  for (let i = 1; i < t.length; ++i)
    need(t[i] > t[i - 1], `${path}[${i}]`, `times must increase strictly (${t[i - 1]} then ${t[i]})`);
  return t;
}

function parseModel(m, path) {
  need(isObj(m), path, 'expected an object');
  const points = [];
  const pointIndex = new Map();
  need(Array.isArray(m.points ?? []), `${path}.points`, 'expected an array');
  (m.points ?? []).forEach((p, i) => {
    const pp = `${path}.points[${i}]`;
    need(isObj(p), pp, 'expected an object');
    const name = str(p.name, `${pp}.name`);
    need(!pointIndex.has(name), `${pp}.name`, `duplicate point "${name}"`);
    const from = p.from === undefined || p.from === null ? null : str(p.from, `${pp}.from`);
    let radius = null;
    if (p.particle !== undefined && p.particle !== null) {
      need(isObj(p.particle), `${pp}.particle`, 'expected an object {mass, radius}');
      num(p.particle.mass, `${pp}.particle.mass`);
      radius = num(p.particle.radius, `${pp}.particle.radius`);
      need(radius > 0, `${pp}.particle.radius`, 'expected > 0');
    }
    pointIndex.set(name, points.length);
    points.push({ name, from, fixed: optBool(p.fixed, `${pp}.fixed`, false), particle: radius === null ? null : { mass: p.particle.mass, radius } });
  });
  points.forEach((p, i) => {
    if (p.from !== null)
      need(pointIndex.has(p.from), `${path}.points[${i}].from`, `unknown point "${p.from}"`);
  });

  const knownPoint = (v, pp) => {
    const name = str(v, pp);
    need(pointIndex.has(name), pp, `unknown point "${name}"`);
    return name;
  };

  const bodies = [];
  const bodyNames = new Set();
  (m.bodies ?? []).forEach((b, i) => {
    const bp = `${path}.bodies[${i}]`;
    need(isObj(b), bp, 'expected an object');
    const name = str(b.name, `${bp}.name`);
    need(!bodyNames.has(name), `${bp}.name`, `duplicate body "${name}"`);
    bodyNames.add(name);
    const size = vec3(b.size, `${bp}.size`);
    size.forEach((s, k) => need(s >= 0, `${bp}.size[${k}]`, 'expected >= 0'));
    bodies.push({ name, center: knownPoint(b.center, `${bp}.center`), size });
  });

  const contacts = [];
  (m.contacts ?? []).forEach((c, i) => {
    const cp = `${path}.contacts[${i}]`;
    need(isObj(c), cp, 'expected an object');
    need(isObj(c.plane), `${cp}.plane`, 'expected {point, normal}');
    const normal = vec3(c.plane.normal, `${cp}.plane.normal`);
    const len = Math.hypot(...normal);
    need(len > 0, `${cp}.plane.normal`, 'expected a non-zero vector');
    contacts.push({
      name: str(c.name, `${cp}.name`),
      point: c.point === undefined ? null : knownPoint(c.point, `${cp}.point`),
      plane: { point: vec3(c.plane.point, `${cp}.plane.point`), normal: normal.map((x) => x / len) },
    });
  });

  const view = m.view ?? {};
  need(isObj(view), `${path}.view`, 'expected an object');
  const planar = optBool(view.planar, `${path}.view.planar`, false);
  const up = view.up === undefined ? (planar ? [0, 1, 0] : [0, 0, 1]) : vec3(view.up, `${path}.view.up`);
  return { name: m.name === undefined ? '' : str(m.name, `${path}.name`), points, pointIndex, bodies, contacts, view: { planar, up } };
}

function parseFrames(f, path, model) {
  need(isObj(f), path, 'expected an object');
  const t = timeAxis(f.t, `${path}.t`);
  const n = t.length;
  need(isObj(f.points ?? {}), `${path}.points`, 'expected an object {point name: [x0,y0,z0, x1,...]}');
  const pointPos = new Map();
  for (const p of model.points) {
    need(f.points?.[p.name] !== undefined, `${path}.points`, `missing positions of point "${p.name}"`);
    pointPos.set(p.name, numbers(f.points[p.name], `${path}.points.${p.name}`, 3 * n));
  }
  for (const k of Object.keys(f.points ?? {}))
    need(model.pointIndex.has(k), `${path}.points.${k}`, 'not a point of model.points');
  const bodyR = new Map();
  for (const b of model.bodies) {
    need(f.bodies?.[b.name] !== undefined, `${path}.bodies`, `missing orientation of body "${b.name}"`);
    bodyR.set(b.name, orientation(f.bodies[b.name], `${path}.bodies.${b.name}`, n));
  }
  return { t, n, pointPos, bodyR };
}

function parseEvents(ev, path, model, t) {
  if (ev === undefined) return [];
  need(Array.isArray(ev), path, 'expected an array');
  return ev.map((e, i) => {
    const ep = `${path}[${i}]`;
    need(isObj(e), ep, 'expected an object {t, name, kind, point}');
    const et = num(e.t, `${ep}.t`);
    need(et >= t[0] && et <= t[t.length - 1], `${ep}.t`, `time ${et} outside [${t[0]}, ${t[t.length - 1]}]`);
    let point = null;
    if (e.point !== undefined && e.point !== null) {
      point = str(e.point, `${ep}.point`);
      need(model.pointIndex.has(point), `${ep}.point`, `unknown point "${point}"`);
    }
    return { t: et, name: str(e.name, `${ep}.name`), kind: str(e.kind, `${ep}.kind`), point };
  }).sort((a, b) => a.t - b.t);
}

// Signals: {name: [n values]}.
function parseSignals(s, path, n) {
  const out = new Map();
  if (s === undefined) return out;
  need(isObj(s), path, 'expected an object {signal name: [values]}');
  for (const [k, v] of Object.entries(s)) out.set(k, numbers(v, `${path}.${k}`, n));
  return out;
}

// Units: {signal name: unit string}, every key a known signal.
function parseUnits(u, path, signals) {
  if (u === undefined) return {};
  need(isObj(u), path, 'expected an object {signal name: unit}');
  for (const [k, v] of Object.entries(u)) {
    need(signals.has(k), `${path}.${k}`, 'not a signal of $.signals');
    str(v, `${path}.${k}`);
  }
  return u;
}

function parseImpulse(d, path, model) {
  need(isObj(d), path, 'expected an object');
  const velocities = new Map();
  need(isObj(d.velocities), `${path}.velocities`, 'expected {point name: {before:[3], after:[3]}}');
  for (const [k, v] of Object.entries(d.velocities)) {
    need(model.pointIndex.has(k), `${path}.velocities.${k}`, 'not a point of model.points');
    velocities.set(k, { before: vec3(v?.before, `${path}.velocities.${k}.before`), after: vec3(v?.after, `${path}.velocities.${k}.after`) });
  }
  const impulses = (d.impulses ?? []).map((c, i) => {
    const ip = `${path}.impulses[${i}]`;
    const point = str(c?.point, `${ip}.point`);
    need(model.pointIndex.has(point), `${ip}.point`, `unknown point "${point}"`);
    return { name: str(c.name, `${ip}.name`), point, P_N: vec3(c.P_N, `${ip}.P_N`) };
  });
  const speeds = (d.speeds ?? []).map((s, i) => ({
    name: str(s?.name, `${path}.speeds[${i}].name`),
    before: num(s.before, `${path}.speeds[${i}].before`),
    after: num(s.after, `${path}.speeds[${i}].after`),
  }));
  need(isObj(d.energy), `${path}.energy`, 'expected {before, after}');
  const energy = { before: num(d.energy.before, `${path}.energy.before`), after: num(d.energy.after, `${path}.energy.after`) };
  return { velocities, impulses, speeds, energy };
}

function parseAttitude(d, path, n) {
  need(isObj(d), path, 'expected an object');
  need(isObj(d.body), `${path}.body`, 'expected {size}');
  const size = vec3(d.body.size, `${path}.body.size`);
  const target = numbers(d.target?.R_NT, `${path}.target.R_NT`, 9);
  need(Array.isArray(d.controllers) && d.controllers.length > 0, `${path}.controllers`, 'expected a non-empty array');
  const names = new Set();
  const controllers = d.controllers.map((c, i) => {
    const cp = `${path}.controllers[${i}]`;
    need(isObj(c), cp, 'expected an object');
    const name = str(c.name, `${cp}.name`);
    need(!names.has(name), `${cp}.name`, `duplicate controller "${name}"`);
    names.add(name);
    return {
      name,
      R: orientation(c, cp, n),
      torque_N: numbers(c.torque_N, `${cp}.torque_N`, 3 * n),
      error: numbers(c.error, `${cp}.error`, n),
      // null or absent: the law has no Lyapunov function (it is left out of the V plot).
      V: c.V === undefined || c.V === null ? null : numbers(c.V, `${cp}.V`, n),
    };
  });
  let monteCarlo = null;
  if (d.monte_carlo !== undefined) {
    const mp = `${path}.monte_carlo`;
    need(isObj(d.monte_carlo), mp, 'expected {J_max, runs}');
    monteCarlo = {
      J_max: num(d.monte_carlo.J_max, `${mp}.J_max`),
      runs: (d.monte_carlo.runs ?? []).map((r, i) => {
        const rp = `${mp}.runs[${i}]`;
        const controller = str(r?.controller, `${rp}.controller`);
        need(names.has(controller), `${rp}.controller`, `unknown controller "${controller}"`);
        // null settling time: the run did not settle within the horizon.
        const settling = r.settling_time === null ? null : num(r.settling_time, `${rp}.settling_time`);
        return { controller, J_principal_max: num(r.J_principal_max, `${rp}.J_principal_max`), settling_time: settling };
      }),
    };
  }
  return { body: { size }, target, controllers, monteCarlo };
}

function plotSignalNames(v) {
  need(Array.isArray(v), '$.plot_signals', 'expected an array of signal names');
  return v.map((s, i) => str(s, `$.plot_signals[${i}]`));
}

export function parseDocument(raw) {
  need(isObj(raw), '$', 'expected a JSON object');
  need(raw.format === FORMAT_NAME, '$.format', `expected "${FORMAT_NAME}"`);
  need(raw.version === FORMAT_VERSION, '$.version', `expected ${FORMAT_VERSION}, got ${JSON.stringify(raw.version)}`);
  need(KINDS.includes(raw.kind), '$.kind', `expected one of ${KINDS.join(', ')}`);
  const model = parseModel(raw.model ?? {}, '$.model');
  if (raw.kind === 'impulse')
    need(raw.frames?.t?.length === 1, '$.frames.t', 'an impulse document holds exactly one sample');
  const frames = parseFrames(raw.frames, '$.frames', model);
  const doc = {
    kind: raw.kind,
    title: raw.title === undefined ? model.name : str(raw.title, '$.title'),
    model,
    ...frames,
    events: parseEvents(raw.events, '$.events', model, frames.t),
    signals: parseSignals(raw.signals, '$.signals', frames.n),
    units: {},
    plotSignals: raw.plot_signals === undefined ? null : plotSignalNames(raw.plot_signals),
    impulse: null,
    attitude: null,
  };
  doc.units = parseUnits(raw.signal_units, '$.signal_units', doc.signals);
  if (doc.plotSignals)
    doc.plotSignals.forEach((s, i) => need(doc.signals.has(s), `$.plot_signals[${i}]`, `unknown signal "${s}"`));
  if (raw.kind === 'impulse') doc.impulse = parseImpulse(raw.impulse, '$.impulse', model);
  if (raw.kind === 'attitude') doc.attitude = parseAttitude(raw.attitude, '$.attitude', frames.n);
  return doc;
}

// Sample shown at time t: the last sample at or before t (clamped). The scene
// shows kanedyn's samples as they are, never an interpolation between them.
export function sampleIndex(t, time) {
  const n = time.length;
  if (!(t > time[0])) return 0;
  if (t >= time[n - 1]) return n - 1;
  let lo = 0, hi = n - 1; // time[lo] <= t < time[hi]
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (time[mid] <= t) lo = mid; else hi = mid;
  }
  return lo;
}

export function pointAt(doc, name, i) {
  const a = doc.pointPos.get(name);
  return [a[3 * i], a[3 * i + 1], a[3 * i + 2]];
}

// Chain segments [from, to] for every point with a `from:`.
export function chainSegments(model) {
  return model.points.filter((p) => p.from !== null).map((p) => [p.from, p.name]);
}

// Axis-aligned bounds of every point over every sample (scene framing).
export function bounds(doc) {
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  const add = (x, y, z) => {
    const v = [x, y, z];
    for (let k = 0; k < 3; ++k) { lo[k] = Math.min(lo[k], v[k]); hi[k] = Math.max(hi[k], v[k]); }
  };
  for (const a of doc.pointPos.values())
    for (let i = 0; i < a.length; i += 3) add(a[i], a[i + 1], a[i + 2]);
  for (const c of doc.model.contacts) add(...c.plane.point);
  if (lo[0] === Infinity) { add(-1, -1, -1); add(1, 1, 1); }
  const extent = Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1e-6);
  return { lo, hi, center: [0, 1, 2].map((k) => (lo[k] + hi[k]) / 2), extent };
}
