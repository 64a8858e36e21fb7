#!/usr/bin/env node
// backends/webgl/run.mjs: renders an export (`ohref-gles JOB --export-webgl DIR`) in headless
// Chromium on SwiftShader and writes the capture (one EXR with ohref's layer names).
//
//   node run.mjs DIR -o capture.exr [--mode frame|ids] [--bench N] [--page PATH] [--timeout S] [--diag LIST] [--quiet]
//
// It serves, on 127.0.0.1 (a free port), backends/webgl/ as /webgl/, backends/shaders/ as
// /shaders/ and DIR as /data/, and takes the page's POSTs: /capture (the EXR), /result (renderer
// and timings, printed), /error. --page serves another page of backends/webgl (the capture test's);
// --diag passes diagnostics to the page (main.js: half-toward-zero, explicit-lod).
// Chromium is the real binary (/usr/lib/chromium/chromium, or $OHREF_CHROMIUM), not the
// /usr/bin/chromium wrapper, which adds flags from /etc/chromium.d; its profile is a fresh folder,
// removed at the end. Exit 0 done, 2 bad arguments or input, 3 a failure in the page or the
// browser, 4 Chromium or playwright-core is not installed (the message says which).
import http from 'node:http';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { kChromiumArgs, chromiumPath } from './chromium.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const shaders = path.join(here, '..', 'shaders');

function usage(message) {
  process.stderr.write(`run.mjs: ${message}\nusage: node run.mjs DIR -o capture.exr [--mode frame|ids] [--bench N] [--page PATH] [--timeout S] [--diag LIST] [--quiet]\n`);
  process.exit(2);
}

function parse(argv) {
  const o = { dir: null, out: null, mode: 'frame', bench: 0, page: 'index.html', timeout: 600, quiet: false, diag: '' };
  for (let i = 0; i < argv.length; ++i) {
    const a = argv[i], next = () => { if (i + 1 >= argv.length) usage(`${a} needs a value`); return argv[++i]; };
    if (a === '-o' || a === '--output') o.out = next();
    else if (a === '--mode') o.mode = next();
    else if (a === '--bench') o.bench = Number(next());
    else if (a === '--page') o.page = next();
    else if (a === '--timeout') o.timeout = Number(next());
    else if (a === '--quiet') o.quiet = true;
    else if (a === '--diag') o.diag = next();
    else if (a.startsWith('-')) usage(`unknown option ${a}`);
    else if (!o.dir) o.dir = a;
    else usage(`one export folder, not ${a}`);
  }
  if (!o.dir && o.page === 'index.html') usage('no export folder');
  if (o.mode !== 'frame' && o.mode !== 'ids') usage(`--mode ${o.mode}: expected frame or ids`);
  if (!o.out && !(o.bench > 0)) usage('-o is needed (or --bench N)');
  if (o.dir && !fs.existsSync(path.join(o.dir, 'manifest.json'))) usage(`${o.dir}/manifest.json does not exist`);
  return o;
}

const kTypes = { '.html': 'text/html', '.js': 'text/javascript', '.mjs': 'text/javascript', '.json': 'application/json' };

function serveFile(res, root, rel) {
  const file = path.resolve(root, rel);
  if (!file.startsWith(path.resolve(root) + path.sep) || !fs.existsSync(file) || !fs.statSync(file).isFile()) {
    res.writeHead(404).end();
    return;
  }
  res.writeHead(200, { 'Content-Type': kTypes[path.extname(file)] ?? 'application/octet-stream', 'Cache-Control': 'no-store' });
  fs.createReadStream(file).pipe(res);
}

function readBody(req) {
  return new Promise((resolve, reject) => {
    const chunks = [];
    req.on('data', (c) => chunks.push(c));
    req.on('end', () => resolve(Buffer.concat(chunks)));
    req.on('error', reject);
  });
}

export { kChromiumArgs } from './chromium.mjs';

async function main() {
  const o = parse(process.argv.slice(2));
  if (!fs.existsSync(chromiumPath)) {
    process.stderr.write(`run.mjs: ${chromiumPath} is not installed (Debian: apt-get install chromium; or set OHREF_CHROMIUM)\n`);
    process.exit(4);
  }
  let chromium;
  try {
    ({ chromium } = await import('playwright-core'));
  } catch {
    process.stderr.write(`run.mjs: playwright-core is not installed (cd ${here} && npm ci)\n`);
    process.exit(4);
  }
  let settle;
  const done = new Promise((resolve) => { settle = resolve; });
  const result = { capture: null, result: null, error: null };
  const server = http.createServer(async (req, res) => {
    const url = new URL(req.url, 'http://127.0.0.1');
    if (req.method === 'POST') {
      const body = await readBody(req);
      res.writeHead(204).end();
      if (url.pathname === '/capture') result.capture = body;
      else if (url.pathname === '/result') { result.result = JSON.parse(body.toString()); settle(); }
      else if (url.pathname === '/error') { result.error = body.toString(); settle(); }
      return;
    }
    if (url.pathname === '/') return serveFile(res, here, o.page);
    if (url.pathname === '/favicon.ico') return res.writeHead(204).end();
    if (url.pathname.startsWith('/webgl/')) return serveFile(res, here, url.pathname.slice('/webgl/'.length));
    if (url.pathname.startsWith('/shaders/')) return serveFile(res, shaders, url.pathname.slice('/shaders/'.length));
    if (url.pathname.startsWith('/data/') && o.dir) return serveFile(res, o.dir, url.pathname.slice('/data/'.length));
    res.writeHead(404).end();
  });
  await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
  const port = server.address().port;
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'ohref-webgl-profile-'));
  let context = null, status = 0;
  const started = Date.now();
  try {
    context = await chromium.launchPersistentContext(profile, { executablePath: chromiumPath, headless: true, args: kChromiumArgs });
    const page = context.pages()[0] ?? await context.newPage();
    page.on('console', (m) => { if (!o.quiet || m.type() === 'error') process.stderr.write(`page: ${m.text()}\n`); });
    page.on('pageerror', (e) => { result.error = String(e); settle(); });
    const query = new URLSearchParams({ mode: o.mode, bench: String(o.bench), diag: o.diag });
    await page.goto(`http://127.0.0.1:${port}/?${query}`);
    const timer = setTimeout(() => { result.error = `no result after ${o.timeout} s`; settle(); }, o.timeout * 1000);
    await done;
    clearTimeout(timer);
  } catch (e) {
    result.error = String(e && e.message ? e.message : e);
  } finally {
    if (context) await context.close().catch(() => {});
    server.close();
    fs.rmSync(profile, { recursive: true, force: true });
  }
  if (result.error) {
    process.stderr.write(`run.mjs: ${result.error}\n`);
    process.exit(3);
  }
  const r = result.result;
  if (o.out) {
    if (!result.capture) { process.stderr.write('run.mjs: the page sent no capture\n'); process.exit(3); }
    fs.writeFileSync(o.out, result.capture);
  }
  if (!o.quiet || o.bench > 0) {
    if (r.timings) for (const t of r.timings) process.stdout.write(`  ${t.pass.padEnd(10)} ${t.ms.toFixed(2).padStart(9)} ms\n`);
    process.stdout.write(`run.mjs: ${o.out ? `wrote ${o.out} ` : ''}(${r.renderer ?? 'page'}; ${((Date.now() - started) / 1000).toFixed(1)} s in all${r.captureMs ? `, capture ${r.captureMs.toFixed(0)} ms` : ''})\n`);
  }
  process.exit(status);
}

main();
