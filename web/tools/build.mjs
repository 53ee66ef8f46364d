// Build web/dist/template.html: one self-contained HTML page (CSS and the
// bundled script inlined) with the data placeholder of FORMAT.md.
// Usage: node tools/build.mjs [output path]   (default dist/template.html)
import * as esbuild from 'esbuild';
import { mkdirSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { PLACEHOLDER } from './placeholder.mjs';

const web = join(dirname(fileURLToPath(import.meta.url)), '..');
const out = process.argv[2] ?? join(web, 'dist', 'template.html');

const result = await esbuild.build({
  entryPoints: [join(web, 'src', 'main.js')],
  bundle: true,
  minify: true,
  format: 'iife',
  target: 'es2020',
  legalComments: 'none',
  charset: 'utf8',
  write: false,
  outdir: 'out',
  logLevel: 'warning',
});
const file = (ext) => {
  const f = result.outputFiles.find((o) => o.path.endsWith(ext));
  if (!f) throw new Error(`esbuild produced no ${ext}`);
  return f.text;
};
// An inline <script>/<style> ends at the first "</script"/"</style"; "<!--"
// changes how the script is tokenized. Escape both in JS (inside strings and
// regexes "<\/" and "\x3C!--" mean the same); refuse them in CSS.
const js = file('.js').replace(/<\/(script)/gi, '<\\/$1').replace(/<!--/g, '\\x3C!--');
const css = file('.css');
if (/<\/style/i.test(css)) throw new Error('CSS contains </style');
if (js.includes(PLACEHOLDER) || css.includes(PLACEHOLDER)) throw new Error('the bundle contains the data placeholder');

const html = `<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<meta name="generator" content="kanedyn web viewer (web/tools/build.mjs)">
<title>kanedyn</title>
<style>
${css}</style>
</head>
<body>
<div id="kanedyn-app"></div>
<script>window.KANEDYN = ${PLACEHOLDER};</script>
<script>
${js}</script>
</body>
</html>
`;
mkdirSync(dirname(out), { recursive: true });
writeFileSync(out, html);
console.log(`wrote ${out} (${(html.length / 1024).toFixed(0)} KiB)`);
