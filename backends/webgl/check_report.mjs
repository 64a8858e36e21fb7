#!/usr/bin/env node
// backends/webgl/check_report.mjs: opens a web page report of ohref (`--html DIR`, ref/verify/
// html_report.h) from file:// in headless Chromium, as a person would, and prints what it saw as
// one JSON object on stdout (tests/html_report_browser_test.cpp asserts on it):
//
//   node check_report.mjs DIR --screenshot OUT.png [--pixel X,Y]
//
// consoleErrors (console errors, page errors and failed loads), scenes (the data-scene of each
// block in page order), firstScene and firstPass (the first divergent pass shown first),
// images / decoded (thumbnails, and those with naturalWidth > 0), then, after a click on the
// first layer of the first divergent pass and on "swipe": swipe (what the large view shows:
// mode, whether the test image is visible, its src, naturalWidth and clip) and readout (the
// pixel values under the pointer at X,Y of that layer, reference and test). OUT.png is the page;
// OUT-viewer.png the large view. Exit 0 done, 2 bad arguments, 3 a failure in the browser, 4
// Chromium or playwright-core is not installed.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { pathToFileURL, fileURLToPath } from 'node:url';
import { kChromiumArgs, chromiumPath } from './chromium.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));

function usage(message) {
  process.stderr.write(`check_report.mjs: ${message}\nusage: node check_report.mjs DIR --screenshot OUT.png [--pixel X,Y]\n`);
  process.exit(2);
}

function parse(argv) {
  const o = { dir: null, screenshot: null, pixel: [0, 0] };
  for (let i = 0; i < argv.length; ++i) {
    const a = argv[i], next = () => { if (i + 1 >= argv.length) usage(`${a} needs a value`); return argv[++i]; };
    if (a === '--screenshot') o.screenshot = next();
    else if (a === '--pixel') o.pixel = next().split(',').map(Number);
    else if (a.startsWith('-')) usage(`unknown option ${a}`);
    else if (!o.dir) o.dir = a;
    else usage(`one report folder, not ${a}`);
  }
  if (!o.dir || !fs.existsSync(path.join(o.dir, 'index.html'))) usage(`${o.dir}/index.html does not exist`);
  if (!o.screenshot) usage('--screenshot is needed');
  if (o.pixel.length !== 2 || o.pixel.some((v) => !Number.isInteger(v) || v < 0)) usage('--pixel X,Y: two whole numbers');
  return o;
}

async function main() {
  const o = parse(process.argv.slice(2));
  if (!fs.existsSync(chromiumPath)) { process.stderr.write(`check_report.mjs: ${chromiumPath} is not installed\n`); process.exit(4); }
  let chromium;
  try {
    ({ chromium } = await import('playwright-core'));
  } catch {
    process.stderr.write(`check_report.mjs: playwright-core is not installed (cd ${here} && npm ci)\n`);
    process.exit(4);
  }
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'ohref-report-profile-'));
  const out = { consoleErrors: [] };
  let context = null, status = 0;
  try {
    context = await chromium.launchPersistentContext(profile, { executablePath: chromiumPath, headless: true, args: kChromiumArgs,
      viewport: { width: 1280, height: 900 } });
    const page = context.pages()[0] ?? await context.newPage();
    page.on('console', (m) => { if (m.type() === 'error') out.consoleErrors.push(m.text()); });
    page.on('pageerror', (e) => out.consoleErrors.push(String(e)));
    page.on('requestfailed', (r) => out.consoleErrors.push(`failed to load ${r.url()}`));
    await page.goto(pathToFileURL(path.resolve(o.dir, 'index.html')).href, { waitUntil: 'load' });
    await page.waitForFunction(() => [...document.images].every((i) => i.complete), null, { timeout: 60000 });
    Object.assign(out, await page.evaluate(() => {
      const blocks = [...document.querySelectorAll('#scenes > [data-scene]')];
      const first = document.querySelector('#scenes > section.scene');
      const thumbs = [...document.querySelectorAll('#scenes img')];
      return {
        scenes: blocks.map((b) => b.dataset.scene),
        oneLine: [...document.querySelectorAll('#scenes > .scene-line')].map((b) => b.dataset.scene),
        firstScene: first ? first.dataset.scene : null,
        firstPass: first ? first.querySelector(':scope > .first-pass')?.dataset.pass ?? null : null,
        firstPassLayer: first ? first.querySelector(':scope > .first-pass .layer')?.dataset.layer ?? null : null,
        images: thumbs.length,
        decoded: thumbs.filter((i) => i.naturalWidth > 0).length,
      };
    }));
    await page.screenshot({ path: o.screenshot });
    if (out.firstPassLayer) {
      await page.click('#scenes > section.scene .first-pass .layer');
      await page.click('#viewer [data-mode="swipe"]');
      await page.$eval('#v-swipe', (s) => { s.value = '30'; s.dispatchEvent(new Event('input')); });
      await page.waitForFunction(() => !document.getElementById('v-readout').textContent.startsWith('loading'), null, { timeout: 60000 });
      await page.waitForFunction(() => document.getElementById('v-test').complete, null, { timeout: 60000 });
      out.swipe = await page.evaluate(() => {
        const t = document.getElementById('v-test');
        return { mode: document.getElementById('viewer').dataset.mode, testVisible: !t.hidden && getComputedStyle(t).display !== 'none',
          testSrc: t.getAttribute('src'), testNaturalWidth: t.naturalWidth, clip: t.style.clipPath };
      });
      const box = await page.$eval('#v-stage', (s) => { const r = s.getBoundingClientRect(); return { x: r.left, y: r.top, w: r.width, h: r.height }; });
      const viewerTitle = await page.$eval("#v-title", (t) => t.textContent);
      const layer = await page.evaluate(() => {
        const l = window.ohrefReport.scenes.find((s) => s.name === document.querySelector('#scenes > section.scene').dataset.scene)
          .passes.flatMap((p) => p.layers).find((x) => x.name === document.querySelector('#scenes > section.scene .first-pass .layer').dataset.layer);
        return { width: l.width, height: l.height };
      });
      await page.mouse.move(box.x + (o.pixel[0] + 0.5) * box.w / layer.width, box.y + (o.pixel[1] + 0.5) * box.h / layer.height);
      out.readout = await page.$eval('#v-readout', (r) => ({ x: Number(r.dataset.x), y: Number(r.dataset.y),
        reference: r.dataset.reference ? JSON.parse(r.dataset.reference) : null, test: r.dataset.test ? JSON.parse(r.dataset.test) : null,
        text: r.textContent }));
      out.viewerTitle = viewerTitle;
      await page.screenshot({ path: o.screenshot.replace(/\.png$/, '') + '-viewer.png' });
    }
  } catch (e) {
    out.error = String(e && e.message ? e.message : e);
    status = 3;
  } finally {
    if (context) await context.close().catch(() => {});
    fs.rmSync(profile, { recursive: true, force: true });
  }
  process.stdout.write(`${JSON.stringify(out)}\n`);
  process.exit(status);
}

main();
