// ohref's diff report (ref/verify/html_report.h): draws the page from report-data.js
// (window.ohrefReport) and runs the large view. Plain JavaScript, no framework; everything is
// loaded with <script> and <img>, so the page works from file:// (no fetch()).
'use strict';

const report = window.ohrefReport;
window.ohrefReportData = window.ohrefReportData || {};

function el(tag, attrs, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (k === 'class') e.className = v;
    else if (k === 'text') e.textContent = v;
    else if (k.startsWith('data-')) e.setAttribute(k, v);
    else e[k] = v;
  }
  for (const c of children) if (c !== null && c !== undefined) e.append(c);
  return e;
}

function fmt(v, digits = 4) {
  if (v === null || v === undefined) return '—';
  if (v === 0) return '0';
  const a = Math.abs(v);
  return a >= 1e-3 && a < 1e5 ? String(Number(v.toPrecision(digits))) : v.toExponential(digits - 1);
}

function percent(v) { return v === null || v === undefined ? '—' : `${fmt(100 * v, 3)} %`; }

function toleranceText(t) {
  if (t.rule === 'hash') return 'bit-exact: the SHA-256 of the layer\'s bytes must equal the manifest\'s';
  if (t.rule === 'presence') return 'the layer must be in both files';
  let s = `a pixel fails when a channel differs by > ${fmt(t.fail)}`;
  if (t.ulp > 0) s += ` and by > ${t.ulp} half steps`;
  if (t.shift > 0) s += `, unless matched within ${t.shift} px`;
  s += `; the layer passes with ≤ ${percent(t.allowedFailShare)} failing pixels`;
  if (t.raw) s += ' (raw HDR values)';
  return s;
}

function statsRows(layer) {
  const rows = [['verdict', layer.verdict], ['size', `${layer.width}×${layer.height} ${layer.channels.join('')}`]];
  const s = layer.stats;
  if (s && s.sizeMismatch) rows.push(['diff', s.summary]);
  else if (s) {
    rows.push(['max abs', `${fmt(s.maxAbs)}${s.worst[0] >= 0 ? ` at (${s.worst[0]}, ${s.worst[1]})` : ''}`]);
    rows.push(['rmse / psnr', `${fmt(s.rmse)} / ${s.psnr === null ? '∞' : fmt(s.psnr, 4) + ' dB'}`]);
    rows.push(['failing', percent(s.failShare)]);
    if (s.warnShare !== null) rows.push(['over warn', percent(s.warnShare)]);
    rows.push(['ꟻLIP mean', s.flipMean === null ? 'not computed (not a colour layer)' : fmt(s.flipMean)]);
  } else rows.push(['diff', layer.images.reference ? 'not compared' : 'no reference image to compare with']);
  rows.push(['tolerance', toleranceText(layer.tolerance)]);
  if (layer.range) rows.push(['false colour', `${fmt(layer.range[0])} … ${fmt(layer.range[1])}`]);
  return el('table', {}, ...rows.map(([k, v]) => el('tr', {}, el('td', { text: k }), el('td', { text: v }))));
}

function thumb(src, caption) {
  return el('figure', {}, src ? el('img', { src, alt: caption, loading: 'eager', decoding: 'async' }) : el('div', { class: 'none', text: `no ${caption}` }),
    el('figcaption', { text: caption }));
}

function layerRow(scene, layer) {
  const row = el('div', { class: `layer ${layer.changed ? 'changed' : 'unchanged'}`, 'data-layer': layer.name, title: 'open the large view' },
    el('div', { class: 'thumbs' }, thumb(layer.images.reference, 'reference'), thumb(layer.images.test, 'test'),
      thumb(layer.images.heatmap, layer.heatmap ? `${layer.heatmap.metric} (0 … ${fmt(layer.heatmap.scale)})` : 'heatmap')),
    el('div', { class: 'facts' }, el('h4', {}, el('span', { class: `badge ${layer.changed ? 'changed' : 'unchanged'}`, text: layer.verdict }), el('code', { text: layer.name })),
      statsRows(layer)));
  row.addEventListener('click', () => openViewer(scene, layer));
  return row;
}

// changedFirst: the first divergent pass's card puts its changed layers on top.
function passCard(scene, pass, changedFirst = false) {
  const layers = changedFirst ? [...pass.layers].sort((a, b) => b.changed - a.changed) : pass.layers;
  return el('div', { class: `pass ${pass.changed ? 'changed' : 'unchanged'}`, 'data-pass': pass.name },
    el('h4', {}, el('span', { class: `badge ${pass.changed ? 'changed' : 'unchanged'}`, text: pass.changed ? 'changed' : 'unchanged' }), `pass ${pass.name}`),
    ...layers.map((l) => layerRow(scene, l)));
}

function sceneBlock(scene) {
  if (scene.passes.length === 0)  // a match or a skip: one line
    return el('div', { class: 'scene-line', 'data-scene': scene.name, title: scene.message },
      el('span', { class: `badge ${scene.status}`, text: scene.status }), el('strong', { text: scene.name }), ' — ', scene.message);
  const bad = scene.passes.some((p) => p.changed);
  const block = el('section', { class: `scene ${bad ? 'mismatch' : 'pass'}`, 'data-scene': scene.name, id: `scene-${scene.id}` },
    el('h2', {}, el('span', { class: `badge ${scene.status}`, text: scene.status }), scene.name),
    el('p', { class: 'message mono', text: scene.message }),
    scene.verdict && scene.verdict !== scene.message ? el('p', { class: 'message mono', text: scene.verdict }) : null,
    el('p', { class: 'hint', text: `test: ${scene.link || scene.test}${scene.reference ? `; reference: ${scene.reference}` : '; no reference image (only the test is shown)'}` }),
    scene.link ? el('p', { class: 'hint' }, 'the render: ', el('a', { href: scene.link, text: scene.link })) : null);
  const first = scene.passes.find((p) => p.name === scene.firstPass);
  if (first) block.append(el('div', { class: 'first-pass', 'data-pass': first.name }, el('div', { class: 'label', text: `first divergent pass: ${first.name}` }), passCard(scene, first, true)));
  block.append(el('h3', { text: 'every pass, in pipeline order' }), ...scene.passes.map((p) => passCard(scene, p)));
  return block;
}

// ---- the large view ----

const $ = (id) => document.getElementById(id);
const view = { scene: null, layer: null, mode: 'swipe', swipe: 50, data: null, exposure: 0 };

function halfToFloat(h) {
  const s = h & 0x8000 ? -1 : 1, e = (h >> 10) & 0x1f, f = h & 0x3ff;
  if (e === 0) return s * 2 ** -14 * (f / 1024);
  if (e === 31) return f ? NaN : s * Infinity;
  return s * 2 ** (e - 15) * (1 + f / 1024);
}

function decode(side) {
  if (!side) return null;
  const bin = atob(side.base64), bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  const buffer = bytes.buffer;
  const values = side.type === 'f16' ? Array.from(new Uint16Array(buffer), halfToFloat)
    : side.type === 'f32' ? new Float32Array(buffer) : side.type === 'u32' ? new Uint32Array(buffer) : bytes;
  return { ...side, values };
}

// A data file is a script (fetch() of a local file is blocked under file://).
function loadData(layer, done) {
  const key = `${view.scene.id}/${layer.name}`;
  if (window.ohrefReportData[key]) return done(window.ohrefReportData[key]);
  const s = el('script', { src: layer.data });
  s.onload = () => done(window.ohrefReportData[key]);
  s.onerror = () => done(null);
  document.head.append(s);
}

function pixelText(side, x, y) {
  if (!side) return { text: '—', values: null };
  if (x >= side.width || y >= side.height) return { text: 'outside', values: null };
  const n = side.channels.length, i = (y * side.width + x) * n;
  const values = Array.from(side.values.slice(i, i + n));
  const text = side.channels.map((c, k) => side.type === 'u8' ? `${c} ${values[k]} (${fmt(values[k] / 255)})` : `${c} ${fmt(values[k], 6)}`).join('  ');
  return { text, values };
}

// post/tonemap's ACESFilm (Narkowicz 2016) and 1/2.2 gamma, with 2^EV exposure first.
function aces(x) { return Math.min(1, Math.max(0, (x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14))); }

function drawExposed(canvas, side) {
  canvas.width = side.width;
  canvas.height = side.height;
  const ctx = canvas.getContext('2d'), img = ctx.createImageData(side.width, side.height);
  const n = side.channels.length, k = 2 ** view.exposure;
  const idx = ['R', 'G', 'B'].map((c) => side.channels.indexOf(c));
  for (let p = 0; p < side.width * side.height; ++p) {
    for (let c = 0; c < 3; ++c) img.data[4 * p + c] = Math.round(255 * aces(k * side.values[p * n + idx[c]]) ** (1 / 2.2));
    img.data[4 * p + 3] = 255;
  }
  ctx.putImageData(img, 0, 0);
}

function layoutViewer() {
  const { layer } = view, stage = $('v-stage'), zoom = $('v-zoom').value;
  const fit = Math.min((window.innerWidth - 40) / layer.width, (window.innerHeight - 150) / layer.height);
  const scale = zoom === 'fit' ? Math.max(fit, 0.05) : Number(zoom);
  stage.style.width = `${layer.width * scale}px`;
  stage.style.height = `${layer.height * scale}px`;
}

function updateViewer() {
  const { layer, mode } = view;
  const exposed = layer.kind === 'hdr' && view.data && view.exposure !== 0;
  const hasRef = Boolean(layer.images.reference), hasTest = Boolean(layer.images.test);
  $('v-ref').hidden = !hasRef || exposed;
  $('v-ref-canvas').hidden = !hasRef || !exposed;
  const showTest = hasTest && (mode !== 'reference' || !hasRef);
  $('v-test').hidden = !showTest || exposed;
  $('v-test-canvas').hidden = !showTest || !exposed;
  const clip = mode === 'swipe' && hasRef ? `inset(0 0 0 ${view.swipe}%)` : 'none';
  $('v-test').style.clipPath = $('v-test-canvas').style.clipPath = clip;
  $('v-swipe-line').hidden = !(mode === 'swipe' && hasRef && hasTest);
  $('v-swipe-line').style.left = `${view.swipe}%`;
  $('v-heatimg').hidden = !($('v-heat').checked && layer.images.heatmap);
  $('v-heatimg').style.opacity = $('v-heat-opacity').value / 100;
  for (const b of document.querySelectorAll('#viewer [data-mode]')) {
    b.classList.toggle('on', b.dataset.mode === mode);
    b.disabled = b.dataset.mode !== 'test' && !hasRef;
  }
  $('viewer').dataset.mode = mode;
  if (exposed) {
    if (view.data.reference) drawExposed($('v-ref-canvas'), view.data.reference);
    if (view.data.test) drawExposed($('v-test-canvas'), view.data.test);
  }
}

function openViewer(scene, layer) {
  Object.assign(view, { scene, layer, data: null, exposure: 0, mode: layer.images.reference ? 'swipe' : 'test' });
  $('v-title').textContent = `${scene.name} · ${layer.name} (${layer.kind}) · ${layer.verdict}`;
  $('v-ref').src = layer.images.reference || '';
  $('v-test').src = layer.images.test || '';
  $('v-heatimg').src = layer.images.heatmap || '';
  $('v-heat').checked = false;
  $('v-heat').disabled = !layer.images.heatmap;
  $('v-exposure').value = 0;
  $('v-exposure-value').textContent = '0 EV';
  $('v-exposure-box').hidden = true;
  $('v-readout').textContent = layer.data ? 'loading the pixel values…' : 'pixel values are kept for the first changed layer and final only';
  $('v-legend').textContent = layer.heatmap ? `heatmap: ${layer.heatmap.metric}, black 0 … pale yellow ${fmt(layer.heatmap.scale)}` : '';
  $('viewer').hidden = false;
  layoutViewer();
  updateViewer();
  if (layer.data) loadData(layer, (d) => {
    if (view.layer !== layer) return;
    view.data = d ? { reference: decode(d.reference), test: decode(d.test) } : null;
    $('v-readout').textContent = d ? 'move the pointer over the image' : `cannot load ${layer.data}`;
    $('v-exposure-box').hidden = !(d && layer.kind === 'hdr');
  });
}

function closeViewer() { $('viewer').hidden = true; view.layer = null; }

function setMode(mode) { if (view.layer) { view.mode = mode; updateViewer(); } }

function pointerPixel(e) {
  const r = $('v-stage').getBoundingClientRect();
  const fx = (e.clientX - r.left) / r.width, fy = (e.clientY - r.top) / r.height;
  return { fx, x: Math.floor(fx * view.layer.width), y: Math.floor(fy * view.layer.height) };
}

function onPointer(e) {
  if (!view.layer) return;
  const { fx, x, y } = pointerPixel(e);
  if (view.mode === 'swipe' && e.buttons === 1) { view.swipe = Math.round(Math.min(1, Math.max(0, fx)) * 1000) / 10; $('v-swipe').value = view.swipe; updateViewer(); }
  if (!view.data || x < 0 || y < 0 || x >= view.layer.width || y >= view.layer.height) return;
  const ref = pixelText(view.data.reference, x, y), test = pixelText(view.data.test, x, y);
  const out = $('v-readout');
  out.textContent = `(${x}, ${y})  reference: ${ref.text}\n${' '.repeat(String(`(${x}, ${y})`).length)}  test:      ${test.text}`;
  Object.assign(out.dataset, { x, y, reference: JSON.stringify(ref.values), test: JSON.stringify(test.values) });
}

function wireViewer() {
  for (const b of document.querySelectorAll('#viewer [data-mode]')) b.addEventListener('click', () => setMode(b.dataset.mode));
  $('v-close').addEventListener('click', closeViewer);
  $('v-heat').addEventListener('change', updateViewer);
  $('v-heat-opacity').addEventListener('input', updateViewer);
  $('v-swipe').addEventListener('input', () => { view.swipe = Number($('v-swipe').value); if (view.layer) { view.mode = 'swipe'; updateViewer(); } });
  $('v-exposure').addEventListener('input', () => { view.exposure = Number($('v-exposure').value); $('v-exposure-value').textContent = `${view.exposure} EV`; updateViewer(); });
  $('v-zoom').addEventListener('change', () => { if (view.layer) layoutViewer(); });
  $('v-stage').addEventListener('pointermove', onPointer);
  $('v-stage').addEventListener('pointerdown', onPointer);
  window.addEventListener('resize', () => { if (view.layer) layoutViewer(); });
  document.addEventListener('keydown', (e) => {
    if (!view.layer) return;
    if (e.key === 'Escape') closeViewer();
    else if (e.key === 'r') setMode('reference');
    else if (e.key === 't') setMode(view.mode === 'test' ? 'reference' : 'test');
    else if (e.key === 's') setMode('swipe');
    else if (e.key === 'h' && !$('v-heat').disabled) { $('v-heat').checked = !$('v-heat').checked; updateViewer(); }
  });
}

function main() {
  if (!report) { $('scenes').textContent = 'report-data.js is missing or broken: this folder is not a whole report.'; return; }
  document.title = `${report.title}: ${report.summary}`;
  $('title').textContent = report.title;
  $('summary').textContent = report.summary;
  const scenes = $('scenes');
  scenes.textContent = '';
  // Scenes that differ first (the first divergent one on top), then the one-line matches and skips, each in report order.
  const order = [...report.scenes].sort((a, b) => (a.passes.length === 0) - (b.passes.length === 0));
  for (const s of order) scenes.append(sceneBlock(s));
  wireViewer();
}

main();
