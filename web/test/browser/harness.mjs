// Headless system Chromium driven by puppeteer-core: nothing downloaded, no
// network (every request that is not file: or data: is failed and recorded).
import puppeteer from 'puppeteer-core';
import { mkdtempSync, mkdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { inlineData } from '../../tools/placeholder.mjs';

export const WEB = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
export const OUT = join(WEB, 'test', 'out');
export const CHROMIUM = process.env.KANEDYN_CHROMIUM ?? '/usr/bin/chromium';

export async function launch() {
  const profile = mkdtempSync(join(tmpdir(), 'kanedyn-chromium-'));
  const browser = await puppeteer.launch({
    executablePath: CHROMIUM,
    headless: true,
    args: [
      '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update',
      '--disable-sync', '--no-first-run', `--user-data-dir=${profile}`,
      // WebGL without a GPU: SwiftShader, which Chromium only enables on request.
      '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
    ],
  });
  return { browser, close: async () => { await browser.close(); rmSync(profile, { recursive: true, force: true }); } };
}

// Inline `doc` (object or JSON text) into the committed template, write it to
// test/out/<name>.html and return its path.
export function writePage(name, doc) {
  mkdirSync(OUT, { recursive: true });
  const template = readFileSync(join(WEB, 'dist', 'template.html'), 'utf8');
  const path = join(OUT, `${name}.html`);
  writeFileSync(path, inlineData(template, typeof doc === 'string' ? doc : JSON.stringify(doc)));
  return path;
}

// Open a page from file://; collect console errors, page errors and blocked
// requests. Resolves once window.kanedynViewer.ready.
export async function open(browser, htmlPath, { width = 1280, height = 760 } = {}) {
  const page = await browser.newPage();
  await page.setViewport({ width, height });
  const problems = [];
  const blocked = [];
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  await page.setRequestInterception(true);
  page.on('request', (r) => {
    const u = r.url();
    if (u.startsWith('file:') || u.startsWith('data:')) r.continue();
    else { blocked.push(u); r.abort('blockedbyclient'); }
  });
  const started = Date.now();
  await page.goto(pathToFileURL(htmlPath).href, { waitUntil: 'load' });
  await page.waitForFunction(() => window.kanedynViewer?.ready === true, { timeout: 20000 });
  const wallMs = Date.now() - started;
  return { page, problems, blocked, wallMs };
}

// Count pixels of the screenshot (decoded in the page from the PNG itself)
// inside `rect` (CSS px) that `isColour(r,g,b)` accepts, plus how many differ
// from the top-left pixel (a blank image has none).
export async function screenshotStats(page, png, rect) {
  const b64 = Buffer.from(png).toString('base64');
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
    const s = img.width / innerWidth; // device pixels per CSS pixel
    const x0 = Math.max(0, Math.floor(rect.x * s)), y0 = Math.max(0, Math.floor(rect.y * s));
    const w = Math.min(c.width - x0, Math.ceil(rect.w * s)), h = Math.min(c.height - y0, Math.ceil(rect.h * s));
    const d = ctx.getImageData(x0, y0, w, h).data;
    let body = 0;
    // Body orange (0xe0701a) under Lambert shading: red well above blue,
    // green in between. Loose enough for lighting, not met by the grey
    // background, black lines, blue particles or the axes' pure RGB.
    for (let i = 0; i < d.length; i += 4) {
      const r = d[i], g = d[i + 1], bl = d[i + 2];
      if (r > 120 && r - bl > 90 && g > bl + 20 && r - g > 40) body++;
    }
    return { width: img.width, height: img.height, differing, body, region: w * h };
  }, b64, rect);
}

export function saveScreenshot(name, png) {
  mkdirSync(OUT, { recursive: true });
  writeFileSync(join(OUT, `${name}.png`), png);
}
