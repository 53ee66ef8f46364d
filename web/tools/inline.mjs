// Write a self-contained HTML page from the template and one data document:
//   node tools/inline.mjs [--template dist/template.html] DATA.json OUT.html
// The C++ writer does the same substitution (FORMAT.md, "Inlining").
import { readFileSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { inlineData } from './placeholder.mjs';

const args = process.argv.slice(2);
let template = join(dirname(fileURLToPath(import.meta.url)), '..', 'dist', 'template.html');
const t = args.indexOf('--template');
if (t >= 0) { template = args[t + 1]; args.splice(t, 2); }
if (args.length !== 2) {
  console.error('usage: node tools/inline.mjs [--template T.html] DATA.json OUT.html');
  process.exit(2);
}
const json = readFileSync(args[0], 'utf8');
JSON.parse(json); // refuse a file that is not JSON before writing a broken page
writeFileSync(args[1], inlineData(readFileSync(template, 'utf8'), json));
