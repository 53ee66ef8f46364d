// Pages written by the kanedyn program itself, checked in headless system Chromium from file://
// with the network off. Driven by the ctest `web.WebPages.*` (tests/web), which writes the pages
// and a manifest of what kanedyn computed for the same runs:
//   node test/browser/kanedyn_pages.mjs MANIFEST.json
// manifest: [{ name, html, checks: [{ t, points: {P: [x,y,z]} }] (simulate, impulse) or
//              rotations: [{ t, controller, R_NB }] (attitude), events: [{ t, name }],
//              bodies: [names] } or { name, html, timing_only: true }].
// Screenshots go to test/out/kanedyn_<name>.png; load times and frame rates are printed as
// `# ...` lines (reported, not asserted).
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { launch, open, saveScreenshot } from './harness.mjs';

// The scene holds kanedyn's doubles in three.js objects and reads them back through matrixWorld;
// the expected positions are GiNaC evaluations of the same configurations: both round to a few
// ulps of the O(1 m) coordinates, far below the 1e-9 m contract of the issue.
const TOL = 1e-9;

// Pixels of `rgb` class inside `rect` (CSS px) of the PNG, decoded in the page, and how many pixels
// differ from the top-left one (a blank image has none).
async function pixels(page, png, rect) {
  return page.evaluate(async (b64, rect) => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    const c = document.createElement('canvas');
    c.width = img.width; c.height = img.height;
    const ctx = c.getContext('2d');
    ctx.drawImage(img, 0, 0);
    const all = ctx.getImageData(0, 0, c.width, c.height).data;
    let differing = 0;
    for (let i = 0; i < all.length; i += 4)
      if (Math.abs(all[i] - all[0]) + Math.abs(all[i + 1] - all[1]) + Math.abs(all[i + 2] - all[2]) > 30) differing++;
    const s = img.width / innerWidth;
    const x0 = Math.max(0, Math.floor(rect.x * s)), y0 = Math.max(0, Math.floor(rect.y * s));
    const w = Math.min(c.width - x0, Math.ceil(rect.w * s)), h = Math.min(c.height - y0, Math.ceil(rect.h * s));
    const d = ctx.getImageData(x0, y0, w, h).data;
    let body = 0, particle = 0;
    for (let i = 0; i < d.length; i += 4) {
      const r = d[i], g = d[i + 1], b = d[i + 2];
      // Body orange 0xe0701a and particle blue 0x2e86de under Lambert shading (scene.js colours).
      if (r > 120 && r - b > 90 && g > b + 20 && r - g > 40) body++;
      if (b > 120 && b - r > 90 && g > r + 20 && b - g > 40) particle++;
    }
    return { differing, total: img.width * img.height, body, particle, region: w * h };
  }, Buffer.from(png).toString('base64'), rect);
}

const manifest = JSON.parse(readFileSync(process.argv[2], 'utf8'));
const { browser, close } = await launch();
let failures = 0;
try {
  for (const entry of manifest) {
    try {
      const r = await open(browser, entry.html);
      const { page } = r;
      assert.deepEqual(r.problems, [], 'console errors');
      assert.deepEqual(r.blocked, [], 'requests other than file:');
      assert.equal(await page.evaluate(() => window.kanedynViewer.error ?? null), null);
      console.log(`# ${entry.name}: ready in ${r.wallMs} ms (page ${(await page.evaluate(() => window.kanedynViewer.loadMs)).toFixed(0)} ms)`);

      if (!entry.timing_only) await check(page, entry);
      const fps = await page.evaluate(async () => {  // frame rate while playing: reported, not asserted
        const v = window.kanedynViewer;
        v.setSpeed(1); v.play();
        await new Promise(requestAnimationFrame);
        const f0 = v.renderedFrames(), t0 = performance.now();
        await new Promise((done) => setTimeout(done, 1000));
        v.pause();
        return (v.renderedFrames() - f0) / ((performance.now() - t0) / 1000);
      });
      const n = await page.evaluate(() => window.KANEDYN.frames.t.length);
      console.log(`# ${entry.name}: ${n} samples, playing at ${fps.toFixed(1)} frames/s (headless, software WebGL)`);
      await page.close();
      console.log(`ok - ${entry.name}`);
    } catch (e) {
      ++failures;
      console.log(`not ok - ${entry.name}: ${e.message}`);
    }
  }
} finally {
  await close();
}
process.exit(failures ? 1 : 0);

async function check(page, entry) {
  const attitude = entry.rotations !== undefined;
  for (const { t, controller, R_NB } of entry.rotations ?? []) {
    const got = await page.evaluate((n, tt) => window.kanedynViewer.bodyRotation(n, tt), controller, t);
    // The CSV prints 12 digits: R from it is within ~1e-11 of kanedyn's quaternion.
    got.forEach((v, k) => assert.ok(Math.abs(v - R_NB[k]) <= TOL, `${controller} R_NB[${k}] at t = ${t}: page ${v}, kanedyn ${R_NB[k]}`));
  }
  for (const { t, points } of entry.checks ?? [])
    for (const [name, expected] of Object.entries(points)) {
      const got = await page.evaluate((n, tt) => window.kanedynViewer.pointPosition(n, tt), name, t);
      got.forEach((v, k) => assert.ok(Math.abs(v - expected[k]) <= TOL, `${name}[${k}] at t = ${t}: page ${v}, kanedyn ${expected[k]}`));
    }

  // Every event of the run on the timeline (same times and names).
  const events = await page.evaluate(() => window.kanedynViewer.events());
  assert.equal(events.length, entry.events.length, 'number of timeline events');
  const want = [...entry.events].sort((a, b) => a.t - b.t);
  events.forEach((e, k) => {
    assert.equal(e.name, want[k].name);
    assert.ok(Math.abs(e.t - want[k].t) <= 1e-12, `event ${e.name} at ${e.t} vs ${want[k].t}`);  // printed 17 digits
  });

  const names = attitude ? entry.bodies : Object.keys(entry.checks[0].points);
  // What the scene shows of each name: its position, or on the attitude page its R_NB.
  const pose = (n) => page.evaluate((m, a) => a ? window.kanedynViewer.bodyRotation(m) : window.kanedynViewer.pointPosition(m), n, attitude);
  if (attitude || entry.checks.length > 1) {  // scrubbing moves the scene: a click at 60 % of the slider
    await page.evaluate(() => window.kanedynViewer.setTime(0));
    const before = await Promise.all(names.map(pose));
    const box = await (await page.$('.kd-scrub')).boundingBox();
    await page.mouse.click(box.x + 0.6 * box.width, box.y + box.height / 2);
    const after = await Promise.all(names.map(pose));
    const moved = Math.max(...after.map((p, k) => Math.hypot(...p.map((v, i) => v - before[k][i]))));
    assert.ok(moved > 1e-3, `scrubbing moved the scene (largest change ${moved})`);
    await page.evaluate(() => window.kanedynViewer.setTime(0));
  }

  // Screenshot: not blank, and the mechanism's colours (bodies orange, particles blue)
  // around where the page puts it on screen.
  const png = await page.screenshot();
  saveScreenshot(`kanedyn_${entry.name}`, png);
  const targets = entry.bodies.length ? entry.bodies : names;
  let coloured = 0, region = 0, differing = 0, total = 1;
  for (const name of targets) {
    const [x, y] = await page.evaluate((n) => window.kanedynViewer.screenPosition(n), name);
    // 24 px boxes: a whole 30 s rimless wheel run framed at once draws the wheel ~25 px across.
    const s = await pixels(page, png, { x: x - 12, y: y - 12, w: 24, h: 24 });
    coloured += s.body + s.particle;
    region += s.region;
    ({ differing, total } = s);
  }
  assert.ok(differing > 0.01 * total, `screenshot looks blank (${differing} of ${total} pixels differ)`);
  // Not blank: 1 % of the image differs from its corner (sparse line drawings of a whole run
  // framed at once stay near 3 %). 2 % of the boxes around the mechanism: drawn there, not a stray antialiased edge.
  assert.ok(coloured > 0.02 * region, `${coloured} of ${region} pixels of the mechanism's colour`);
}
