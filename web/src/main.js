// Entry of the bundle: read window.KANEDYN (inlined by the writer, see
// FORMAT.md), validate it, build the page of its kind, and expose the test
// hook window.kanedynViewer.
import { parseDocument } from './model.js';
import { simulatePage } from './pages/simulate.js';
import { impulsePage } from './pages/impulse.js';
import { attitudePage } from './pages/attitude.js';
import 'uplot/dist/uPlot.min.css';
import './style.css';

const PAGES = { simulate: simulatePage, impulse: impulsePage, attitude: attitudePage };

function start() {
  const started = performance.now();
  const app = document.getElementById('kanedyn-app');
  try {
    if (window.KANEDYN === null || window.KANEDYN === undefined)
      throw new Error('no data: window.KANEDYN was not inlined (see web/FORMAT.md)');
    const doc = parseDocument(window.KANEDYN);
    document.title = `${doc.title || 'kanedyn'} — ${doc.kind}`;
    const hook = PAGES[doc.kind](app, doc);
    window.kanedynViewer = { ...hook, kind: doc.kind, loadMs: performance.now() - started, ready: true };
  } catch (e) {
    const box = document.createElement('pre');
    box.className = 'kd-error';
    box.textContent = `kanedyn viewer: ${e.message}`;
    app.replaceChildren(box);
    window.kanedynViewer = { ready: true, error: e.message };
    console.error(`kanedyn viewer: ${e.message}`);
  }
}

if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', start);
else start();
