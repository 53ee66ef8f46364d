import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { PLACEHOLDER, inlineData, scriptSafeJson } from '../../tools/placeholder.mjs';
import { pendulumDocument, THETA0, W, L } from '../fixtures/make_pendulum.mjs';
import { plotGroups } from '../../src/pages/simulate.js';
import { parseDocument } from '../../src/model.js';

const WEB = fileURLToPath(new URL('../..', import.meta.url));

test('the committed dist/template.html is what `npm run build` makes from src/', () => {
  const dir = mkdtempSync(join(tmpdir(), 'kanedyn-web-'));
  try {
    execFileSync(process.execPath, [join(WEB, 'tools', 'build.mjs'), join(dir, 'template.html')], { stdio: 'pipe' });
    const fresh = readFileSync(join(dir, 'template.html'), 'utf8');
    const committed = readFileSync(join(WEB, 'dist', 'template.html'), 'utf8');
    assert.ok(fresh === committed, 'dist/template.html is stale: run `npm run build` in web/ and commit it');
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});

test('the template holds the placeholder exactly once, inside a script, and nothing external', () => {
  const html = readFileSync(join(WEB, 'dist', 'template.html'), 'utf8');
  assert.equal(html.split(PLACEHOLDER).length, 2);
  assert.ok(html.includes(`<script>window.KANEDYN = ${PLACEHOLDER};</script>`));
  assert.doesNotMatch(html, /<script[^>]*\ssrc=|<link[^>]*\shref=|@import|https?:\/\/[^"'\s]*\.(js|css)\b/);
});

test('inlined JSON cannot close the script and still parses to the same value', () => {
  const value = { name: 'a</script><script>alert(1)</script>', c: '<!-- x -->', u: '\u2028' };
  const json = JSON.stringify(value);
  const safe = scriptSafeJson(json);
  assert.doesNotMatch(safe, /<\/|<!--/);
  assert.deepEqual(JSON.parse(safe), value);
  const page = inlineData(`a ${PLACEHOLDER} b`, json);
  assert.equal(page, `a ${safe} b`);
  assert.throws(() => inlineData('no placeholder', json));
  assert.throws(() => inlineData(`${PLACEHOLDER}${PLACEHOLDER}`, json));
  // A "$&" in the data must be copied as is (no replacement patterns).
  assert.equal(inlineData(PLACEHOLDER, '"$&"'), '"$&"');
});

test('the committed pendulum fixture is what make_pendulum.mjs makes', () => {
  const committed = readFileSync(join(WEB, 'test', 'fixtures', 'pendulum.json'), 'utf8');
  assert.equal(committed, JSON.stringify(pendulumDocument(301)) + '\n');
});

test('pendulum events are where the closed form says: theta = 0 at crossings, bob on the stop at impacts', () => {
  const d = pendulumDocument(301);
  const stopX = d.model.contacts[0].plane.point[0];
  for (const e of d.events) {
    const th = THETA0 * Math.cos(W * e.t);
    // cos near its zero / maximum evaluated at a rounded time: |d theta| <= theta0 w |dt| ~ 1e-15.
    if (e.kind === 'crossing') assert.ok(Math.abs(th) < 1e-14, `${e.name}: theta = ${th}`);
    else assert.ok(Math.abs(L * Math.sin(th) - stopX) < 1e-14, `${e.name}: x = ${L * Math.sin(th)}`);
  }
  assert.equal(d.events.filter((e) => e.kind === 'crossing').length, 6);
  assert.equal(d.events.filter((e) => e.kind === 'impact').length, 3);
});

test('plot groups: chosen signals, then energy, then constraint residual', () => {
  const raw = pendulumDocument(11);
  assert.deepEqual(plotGroups(parseDocument(raw)).map((g) => [g.title, g.names]),
    [['signals', ['theta', 'omega']], ['energy', ['energy']], ['constraint residual', ['constraint_residual']]]);
  delete raw.plot_signals;
  delete raw.signals.energy;
  delete raw.signal_units.energy;
  assert.deepEqual(plotGroups(parseDocument(raw)).map((g) => g.names), [['theta', 'omega'], ['constraint_residual']]);
});

test('tick labels stay distinct at rounding-level ranges', async () => {
  const { tickLabel } = await import('../../src/plots.js');
  assert.deepEqual([0, 5e-17, 1e-16, 1.5e-16].map((v) => tickLabel(v, 5e-17)), ['0', '5e-17', '1.0e-16', '1.5e-16']);
  assert.deepEqual([0.25, 0.5, 1].map((v) => tickLabel(v, 0.25)), ['0.25', '0.5', '1']);
  assert.equal(tickLabel(2e5, 1e5), '2e+5');
});
