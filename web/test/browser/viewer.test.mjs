// The viewer in headless system Chromium, from file:// with the network off:
// pages of the three fixtures, checked against the data they were made from.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { launch, open, writePage, screenshotStats, saveScreenshot, WEB } from './harness.mjs';
import { pendulumDocument } from '../fixtures/make_pendulum.mjs';

const fixture = (name) => JSON.parse(readFileSync(join(WEB, 'test', 'fixtures', `${name}.json`), 'utf8'));

// The scene copies kanedyn's numbers into three.js objects (doubles) and reads
// them back through matrixWorld: exact in practice; 1e-9 m is the contract.
const TOL = 1e-9;

let browser, close;
before(async () => { ({ browser, close } = await launch()); });
after(async () => { await close?.(); });

function last(t, time) { // the sample the page must show at time t
  let i = 0;
  while (i + 1 < time.length && time[i + 1] <= t) ++i;
  return i;
}

function near(actual, expected, what) {
  assert.equal(actual.length, expected.length, what);
  actual.forEach((v, k) => assert.ok(Math.abs(v - expected[k]) <= TOL, `${what}[${k}]: ${v} vs ${expected[k]}`));
}

async function clean(r) {
  assert.deepEqual(r.problems, [], 'console errors');
  assert.deepEqual(r.blocked, [], 'requests other than file:');
  assert.equal(await r.page.evaluate(() => window.kanedynViewer.error ?? null), null);
}

// Screenshot saved to test/out; not blank, and body-coloured pixels within a
// box of `half` CSS px around each of `names`' screen positions.
async function bodiesVisible(page, shot, names, half = 40) {
  const png = await page.screenshot();
  saveScreenshot(shot, png);
  for (const name of names) {
    const [x, y] = await page.evaluate((n) => window.kanedynViewer.screenPosition(n), name);
    const s = await screenshotStats(page, png, { x: x - half, y: y - half, w: 2 * half, h: 2 * half });
    assert.ok(s.differing > s.width * s.height * 0.05, `${shot}: screenshot looks blank (${s.differing} differing pixels)`);
    // At least 5 % of the box: a body drawn there, not a stray antialiased edge.
    assert.ok(s.body > 0.05 * s.region, `${shot}: ${s.body} of ${s.region} body-coloured pixels around ${name} at (${x.toFixed(0)}, ${y.toFixed(0)})`);
  }
}

test('simulate page: pendulum', async () => {
  const raw = fixture('pendulum');
  const r = await open(browser, writePage('pendulum', raw));
  const { page } = r;
  await clean(r);
  const t = raw.frames.t;
  // Two sample times and one between samples (shows the sample before it).
  for (const time of [t[0], t[120], (t[200] + t[201]) / 2]) {
    const i = last(time, t);
    for (const name of ['P', 'G']) {
      const got = await page.evaluate((n, tt) => window.kanedynViewer.pointPosition(n, tt), name, time);
      near(got, raw.frames.points[name].slice(3 * i, 3 * i + 3), `${name} at t = ${time}`);
    }
    const R = await page.evaluate((tt) => window.kanedynViewer.bodyRotation('rod', tt), time);
    near(R, raw.frames.bodies.rod.R_NB.slice(9 * i, 9 * i + 9), `R_NB of rod at t = ${time}`);
  }

  const events = await page.evaluate(() => window.kanedynViewer.events());
  assert.deepEqual(events, raw.events.map(({ t, name, kind }) => ({ t, name, kind })).sort((a, b) => a.t - b.t));
  assert.equal(await page.evaluate(() => document.querySelectorAll('.uplot').length), 3, 'signals, energy, residual plots');

  // Planar model: front view, looking along -z.
  near(await page.evaluate(() => window.kanedynViewer.cameraDirection()), [0, 0, 1], 'camera direction');

  // Scrub with the mouse: a click at 30 % of the slider.
  await page.evaluate(() => window.kanedynViewer.setTime(0));
  const p0 = await page.evaluate(() => window.kanedynViewer.pointPosition('P'));
  const cursors = () => page.evaluate(() => Array.from(document.querySelectorAll('.kd-plot-cursor'), (c) => parseFloat(c.style.left)));
  const c0 = await cursors();
  const box = await (await page.$('.kd-scrub')).boundingBox();
  await page.mouse.click(box.x + 0.3 * box.width, box.y + box.height / 2);
  const ts = await page.evaluate(() => window.kanedynViewer.time());
  assert.ok(ts > 0.2 * t.at(-1) && ts < 0.4 * t.at(-1), `scrubbed to t = ${ts}`);
  const p1 = await page.evaluate(() => window.kanedynViewer.pointPosition('P'));
  const i1 = last(ts, t);
  near(p1, raw.frames.points.P.slice(3 * i1, 3 * i1 + 3), 'P after scrubbing');
  assert.ok(Math.hypot(p1[0] - p0[0], p1[1] - p0[1]) > 0.05, 'scrubbing moved the bob');
  // Every plot's cursor moved right with the scene time (same x scale in all).
  const c1 = await cursors();
  assert.equal(c1.length, 3);
  c1.forEach((x, k) => assert.ok(x > c0[k] + 50, `plot ${k} cursor ${c0[k]} -> ${x} px`));

  await page.evaluate(() => window.kanedynViewer.setTime(0));
  await bodiesVisible(page, 'pendulum', ['rod']);

  // Play through impacts at x10 with loop on: time moves, a flash appears.
  const flashed = await page.evaluate(async () => {
    const v = window.kanedynViewer;
    v.setSpeed(10); v.setLoop(true); v.play();
    let most = 0;
    const end = performance.now() + 1500;
    while (performance.now() < end) { most = Math.max(most, v.flashes()); await new Promise(requestAnimationFrame); }
    v.pause();
    return most;
  });
  assert.ok(flashed > 0, 'a flash at the stop while playing through an impact');
});

test('impulse page: four-bar', async () => {
  const raw = fixture('fourbar_impulse');
  const r = await open(browser, writePage('fourbar_impulse', raw));
  const { page } = r;
  await clean(r);
  for (const [name, pos] of Object.entries(raw.frames.points))
    near(await page.evaluate((n) => window.kanedynViewer.pointPosition(n), name), pos, `point ${name}`);
  for (const [name, { R_NB }] of Object.entries(raw.frames.bodies))
    near(await page.evaluate((n) => window.kanedynViewer.bodyRotation(n), name), R_NB, `R_NB of ${name}`);
  assert.equal(await page.evaluate(() => window.kanedynViewer.arrowCount()), 2 * Object.keys(raw.impulse.velocities).length + raw.impulse.impulses.length);
  const cells = await page.evaluate(() => Array.from(document.querySelectorAll('.kd-table td'), (td) => td.textContent));
  for (const s of ['u1 (crank rate) [rad/s]', '2', '-1', '-3', 'stop', 'E', '4.50000', '0.900000', '0.225000', '0.250000'])
    assert.ok(cells.includes(s), `table shows ${s} (cells: ${cells.join(' | ')})`);
  await bodiesVisible(page, 'fourbar_impulse', ['crank', 'coupler', 'rocker'], 20);
});

test('attitude page: PD vs sliding mode', async () => {
  const raw = fixture('attitude');
  const r = await open(browser, writePage('attitude', raw));
  const { page } = r;
  await clean(r);
  const t = raw.frames.t;
  // Truth: every fixture rotation is about z by the error angle, R = Rz(error).
  for (const c of raw.attitude.controllers) {
    for (const i of [0, 2, 5]) {
      const th = c.error[i];
      const R = await page.evaluate((n, tt) => window.kanedynViewer.bodyRotation(n, tt), c.name, t[i]);
      near(R, [Math.cos(th), -Math.sin(th), 0, Math.sin(th), Math.cos(th), 0, 0, 0, 1], `${c.name} R_NB at t = ${t[i]}`);
    }
  }
  assert.deepEqual(await page.evaluate(() => window.kanedynViewer.events()), raw.events.map(({ t, name, kind }) => ({ t, name, kind })));
  assert.equal(await page.evaluate(() => window.kanedynViewer.hasScatter()), true);
  assert.equal(await page.evaluate(() => document.querySelectorAll('.uplot').length), 4, 'error, torque, V, Monte Carlo scatter');
  await page.evaluate(() => window.kanedynViewer.setTime(0));
  const R0 = await page.evaluate(() => window.kanedynViewer.bodyRotation('PD'));
  const box = await (await page.$('.kd-scrub')).boundingBox();
  await page.mouse.click(box.x + 0.6 * box.width, box.y + box.height / 2);
  const R1 = await page.evaluate(() => window.kanedynViewer.bodyRotation('PD'));
  assert.ok(Math.abs(R1[0] - R0[0]) > 0.1, 'scrubbing turned the body');
  await page.evaluate(() => window.kanedynViewer.setTime(0));
  await bodiesVisible(page, 'attitude', ['PD', 'sliding']);
});

test('a 10 000-sample run: load time and frame rate (reported, not asserted)', async (t) => {
  const r = await open(browser, writePage('pendulum_10000', pendulumDocument(10000)));
  const { page } = r;
  await clean(r);
  const { loadMs, fps } = await page.evaluate(async () => {
    const v = window.kanedynViewer;
    v.setSpeed(1); v.play();
    await new Promise(requestAnimationFrame);
    const f0 = v.renderedFrames(), t0 = performance.now();
    await new Promise((done) => setTimeout(done, 2000));
    const fps = (v.renderedFrames() - f0) / ((performance.now() - t0) / 1000);
    v.pause();
    return { loadMs: v.loadMs, fps };
  });
  const report = `10 000 samples: parse+build ${loadMs.toFixed(0)} ms in page, ${r.wallMs} ms from navigation to ready; playing at ${fps.toFixed(1)} frames/s (headless, software WebGL)`;
  t.diagnostic(report);
  assert.ok(fps > 0, 'the page renders while playing');
});

test('hostile names stay text: no script end, no markup', async () => {
  const raw = fixture('attitude');
  const evil = '<img src=x onerror="window.pwned=1"></script><script>window.pwned=2</script><!--';
  raw.title = evil;
  raw.attitude.controllers[0].name = evil;
  raw.attitude.monte_carlo.runs.forEach((run) => { if (run.controller === 'PD') run.controller = evil; });
  raw.events[0].name = evil;
  raw.events[0].kind = evil;
  const r = await open(browser, writePage('hostile', raw));
  await clean(r);
  const { page } = r;
  assert.equal(await page.evaluate(() => window.pwned ?? null), null);
  assert.equal(await page.evaluate(() => document.querySelectorAll('img').length), 0);
  assert.equal(await page.evaluate(() => document.querySelector('h1').textContent), evil);
  assert.ok((await page.evaluate(() => document.querySelector('.kd-legend').textContent)).includes(evil));
  assert.deepEqual((await page.evaluate(() => window.kanedynViewer.events())).map((e) => e.name), [evil]);
});

test('a refused document shows its fault and logs one console error', async () => {
  const raw = fixture('pendulum');
  raw.frames.points.P.pop();
  const r = await open(browser, writePage('refused', raw));
  assert.equal(r.problems.length, 1);
  assert.match(r.problems[0], /\$\.frames\.points\.P: expected 903 numbers, got 902/);
  assert.match(await r.page.evaluate(() => document.querySelector('.kd-error').textContent), /frames\.points\.P/);
});
