import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { parseDocument, rotationFromQuaternion, sampleIndex, chainSegments, bounds, FormatError } from '../../src/model.js';

const fixture = (name) => JSON.parse(readFileSync(new URL(`../fixtures/${name}.json`, import.meta.url), 'utf8'));

test('every fixture parses, with one position series per point and one R_NB per body', () => {
  for (const name of ['pendulum', 'fourbar_impulse', 'attitude']) {
    const raw = fixture(name);
    const doc = parseDocument(raw);
    assert.equal(doc.kind, raw.kind);
    assert.equal(doc.n, raw.frames.t.length);
    for (const p of doc.model.points) assert.equal(doc.pointPos.get(p.name).length, 3 * doc.n);
    for (const b of doc.model.bodies) assert.equal(doc.bodyR.get(b.name).length, 9 * doc.n);
  }
});

test('positions and R_NB are kept bit for bit (the page never recomputes them)', () => {
  const raw = fixture('pendulum');
  const doc = parseDocument(raw);
  assert.deepEqual(Array.from(doc.pointPos.get('P')), raw.frames.points.P);
  assert.deepEqual(Array.from(doc.bodyR.get('rod')), raw.frames.bodies.rod.R_NB);
});

test('q_NB about z by theta gives R_NB = Rz(theta) (closed form, to rounding)', () => {
  for (const th of [0, 0.3, -1.2, Math.PI / 2, 3]) {
    const R = rotationFromQuaternion(Math.cos(th / 2), 0, 0, Math.sin(th / 2));
    const c = Math.cos(th), s = Math.sin(th);
    const expected = [c, -s, 0, s, c, 0, 0, 0, 1];
    // Two products of cos/sin of th/2 each: a few ulps of 1.
    R.forEach((v, k) => assert.ok(Math.abs(v - expected[k]) < 1e-15, `theta ${th} [${k}]: ${v} vs ${expected[k]}`));
  }
});

test('a general unit quaternion gives an orthonormal R with det +1 that maps its axis to itself', () => {
  const axis = [1, -2, 2].map((x) => x / 3), th = 0.7;
  const R = rotationFromQuaternion(Math.cos(th / 2), ...axis.map((x) => x * Math.sin(th / 2)));
  const row = (i) => R.slice(3 * i, 3 * i + 3);
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  // Rounding of sums of a few products of numbers <= 1: 1e-15.
  for (let i = 0; i < 3; ++i) for (let j = 0; j < 3; ++j) assert.ok(Math.abs(dot(row(i), row(j)) - (i === j ? 1 : 0)) < 1e-15);
  const Ra = [0, 1, 2].map((i) => dot(row(i), axis));
  Ra.forEach((v, k) => assert.ok(Math.abs(v - axis[k]) < 1e-15));
  assert.ok(Math.abs(R[0] + R[4] + R[8] - (1 + 2 * Math.cos(th))) < 1e-15, 'trace = 1 + 2 cos(theta)');
});

test('sampleIndex: the last sample at or before t, clamped', () => {
  const t = Float64Array.from([0, 0.1, 0.2, 0.5]);
  assert.equal(sampleIndex(-1, t), 0);
  assert.equal(sampleIndex(0, t), 0);
  assert.equal(sampleIndex(0.0999, t), 0);
  assert.equal(sampleIndex(0.1, t), 1);
  assert.equal(sampleIndex(0.3, t), 2);
  assert.equal(sampleIndex(0.5, t), 3);
  assert.equal(sampleIndex(9, t), 3);
  assert.equal(sampleIndex(NaN, t), 0);
  assert.equal(sampleIndex(3, Float64Array.from([1])), 0);
});

test('chain segments follow from: and bounds cover every point at every sample', () => {
  const doc = parseDocument(fixture('fourbar_impulse'));
  assert.deepEqual(chainSegments(doc.model), [['O', 'G1'], ['O', 'A'], ['A', 'G2'], ['A', 'B'], ['B', 'E'], ['Q', 'G3'], ['Q', 'B2']]);
  const b = bounds(doc);
  assert.deepEqual(b.lo, [0, 0, 0]);
  assert.deepEqual(b.hi, [1.042535625036333, 0.5606339062590833, 0]);
  assert.equal(b.extent, 1.042535625036333);
});

test('planar models default to y up, others to z up', () => {
  assert.deepEqual(parseDocument(fixture('pendulum')).model.view, { planar: true, up: [0, 1, 0] });
  assert.deepEqual(parseDocument(fixture('attitude')).model.view, { planar: false, up: [0, 0, 1] });
});

// Each broken document must be refused with the JSON path of the fault.
const broken = [
  ['wrong format', (d) => { d.format = 'other'; }, '$.format'],
  ['future version', (d) => { d.version = 2; }, '$.version'],
  ['unknown kind', (d) => { d.kind = 'movie'; }, '$.kind'],
  ['short positions', (d) => { d.frames.points.P.pop(); }, '$.frames.points.P'],
  ['missing point positions', (d) => { delete d.frames.points.G; }, '$.frames.points'],
  ['positions of an unknown point', (d) => { d.frames.points.Z = d.frames.points.P; }, '$.frames.points.Z'],
  ['NaN-like value', (d) => { d.frames.points.P[4] = null; }, '$.frames.points.P[4]'],
  ['time not increasing', (d) => { d.frames.t[2] = d.frames.t[1]; }, '$.frames.t[2]'],
  ['unknown from', (d) => { d.model.points[1].from = 'X'; }, '$.model.points[1].from'],
  ['duplicate point', (d) => { d.model.points[1].name = 'O'; }, '$.model.points[1].name'],
  ['body center unknown', (d) => { d.model.bodies[0].center = 'X'; }, '$.model.bodies[0].center'],
  ['both R_NB and q_NB', (d) => { d.frames.bodies.rod.q_NB = []; }, '$.frames.bodies.rod'],
  ['event outside the run', (d) => { d.events[0].t = -1; }, '$.events[0].t'],
  ['event at unknown point', (d) => { d.events[0].point = 'X'; }, '$.events[0].point'],
  ['signal of wrong length', (d) => { d.signals.theta.pop(); }, '$.signals.theta'],
  ['unit of unknown signal', (d) => { d.signal_units.x = 'm'; }, '$.signal_units.x'],
  ['plot of unknown signal', (d) => { d.plot_signals = ['x']; }, '$.plot_signals[0]'],
  ['zero contact normal', (d) => { d.model.contacts[0].plane.normal = [0, 0, 0]; }, '$.model.contacts[0].plane.normal'],
];
for (const [what, edit, path] of broken) {
  test(`refused: ${what}`, () => {
    const d = fixture('pendulum');
    edit(d);
    assert.throws(() => parseDocument(d), (e) => e instanceof FormatError && e.path === path, `expected a FormatError at ${path}`);
  });
}

test('refused: a non-unit quaternion, and an impulse document with more than one sample', () => {
  const a = fixture('attitude');
  a.attitude.controllers[0].q_NB[0] *= 1.001;
  assert.throws(() => parseDocument(a), (e) => e.path === '$.attitude.controllers[0].q_NB[0..3]');
  const f = fixture('fourbar_impulse');
  f.frames.t = [0, 1];
  assert.throws(() => parseDocument(f), (e) => e.path === '$.frames.t');
});

test('attitude: a law without a Lyapunov function has V null (or absent); a V of the wrong length is refused', () => {
  const raw = fixture('attitude');
  raw.attitude.controllers[0].V = null;
  delete raw.attitude.controllers[1].V;
  const doc = parseDocument(raw);
  assert.equal(doc.attitude.controllers[0].V, null);
  assert.equal(doc.attitude.controllers[1].V, null);
  const bad = fixture('attitude');
  bad.attitude.controllers[0].V.pop();
  assert.throws(() => parseDocument(bad), FormatError);
});
