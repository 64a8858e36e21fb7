// backends/webgl/main.js: the page's entry (index.html). Loads the export (/data/manifest.json,
// /data/data.bin) and the shared shaders (/shaders/), renders the frame (or --mode ids), captures
// every buffer with ohref's layer names into one EXR (capture.js) and POSTs it to the runner
// (/capture), then the renderer string and the timings (/result). Query: ?mode=frame|ids&bench=N
// (bench: N frames after one warm-up, timings only, nothing captured)&diag=LIST (diagnostics,
// comma-separated: half-toward-zero, explicit-lod; frame.js).
import { loadShaders } from './gl.js';
import { kShaderFiles, makePrograms, renderFrame, renderIds } from './frame.js';
import { captureBuffers } from './capture.js';

async function post(path, body) {
  const r = await fetch(path, { method: 'POST', body });
  if (!r.ok) throw new Error(`POST ${path}: HTTP ${r.status}`);
}

// The layers ohref-gles writes in frame mode (every buffer of the frame but triangle_id).
function frameEntries(gl, m, t) {
  const w = m.internalWidth, h = m.internalHeight;
  const at = (name, target, format, extra = {}) =>
    ({ name, framebuffer: target.fbo, attachment: gl.COLOR_ATTACHMENT0, format, width: target.width, height: target.height, ...extra });
  const e = [];
  if (t.shadow) e.push({ name: 'shadow_depth', texture: t.shadow.texture, width: t.shadow.width, height: t.shadow.height, format: 'depth24' });
  e.push({ name: 'depth', texture: t.hdrColor.depth, width: w, height: h, format: 'depth24' });
  e.push(at('hdr_color', t.hdrColor, 'rgba16f'), at('sss_accum', t.sssAccum, 'rgb16f'));
  e.push(at('view_depth', t.surface, 'float', { channel: 0 }), at('skin_mask', t.surface, 'mask', { channel: 1 }));
  if (m.runs.sss) e.push(at('sss_horizontal', t.sssHorizontal, 'rgb16f'), at('sss_blurred', t.sssBlurred, 'rgb16f'), at('hdr_sss', t.hdrSss, 'rgba16f'));
  if (m.runs.bloom) {
    e.push(at('bloom_bright', t.bright, 'rgba16f'));
    t.down.forEach((d, k) => e.push(at(`bloom_down_${k + 1}`, d, 'rgba16f'), at(`bloom_up_${k + 1}`, t.up[k], 'rgba16f')));
    e.push(at('bloom', t.bloom, 'rgba16f'), at('hdr_bloom', t.hdrBloom, 'rgba16f'));
  }
  if (m.runs.dof) e.push(at('background_mask', t.surface, 'mask', { channel: 2 }), at('hdr_dof', t.hdrDof, 'rgba16f'));
  e.push(at('ldr_tonemap', t.ldrTonemap, 'rgba8'));
  if (m.runs.fxaa) e.push(at('ldr_fxaa', t.ldrFxaa, 'rgba8'));
  e.push(at('final', t.finalImage, 'rgba8'));
  return e;
}

function median(v) {
  const s = [...v].sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : 0.5 * (s[s.length / 2 - 1] + s[s.length / 2]);
}

async function main() {
  const params = new URLSearchParams(location.search);
  const mode = params.get('mode') ?? 'frame', bench = Number(params.get('bench') ?? 0);
  const diagnostics = (params.get('diag') ?? '').split(',').filter((d) => d);
  const canvas = document.createElement('canvas');
  canvas.width = canvas.height = 1;
  const gl = canvas.getContext('webgl2', { antialias: false, depth: false, stencil: false, alpha: true });
  if (!gl) throw new Error('no WebGL 2 context');
  if (!gl.getExtension('EXT_color_buffer_float')) throw new Error('EXT_color_buffer_float is missing');
  gl.getExtension('OES_texture_float_linear');
  const info = gl.getExtension('WEBGL_debug_renderer_info');
  const renderer = info ? gl.getParameter(info.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER);
  const manifest = await (await fetch('/data/manifest.json')).json();
  if (manifest.mode !== mode) throw new Error(`the export is for --mode ${manifest.mode}, not ${mode}`);
  const data = await (await fetch('/data/data.bin')).arrayBuffer();
  await loadShaders('/shaders', kShaderFiles);
  const P = makePrograms(gl, diagnostics);
  const render = mode === 'ids' ? renderIds : renderFrame;
  if (bench > 0) {
    const perPass = new Map(), totals = [];
    for (let i = -1; i < bench; ++i) {
      const { timings } = render(gl, P, manifest, data);
      if (i < 0) continue;
      let sum = 0;
      for (const t of timings) {
        if (!perPass.has(t.pass)) perPass.set(t.pass, []);
        perPass.get(t.pass).push(t.ms);
        sum += t.ms;
      }
      totals.push(sum);
    }
    const timings = [...perPass].map(([pass, v]) => ({ pass, ms: median(v) }));
    timings.push({ pass: 'frame', ms: median(totals) });
    await post('/result', JSON.stringify({ renderer, timings, bench }));
    return;
  }
  const { targets: t, timings } = render(gl, P, manifest, data);
  const entries = mode === 'ids'
    ? [{ name: 'triangle_id', framebuffer: t.ids.fbo, attachment: gl.COLOR_ATTACHMENT0, format: 'uint', width: t.ids.width, height: t.ids.height },
      { name: 'depth', texture: t.ids.depth, width: t.ids.width, height: t.ids.height, format: 'depth24' }]
    : frameEntries(gl, manifest, t);
  const start = performance.now();
  const exr = captureBuffers(gl, entries);
  const captureMs = performance.now() - start;
  await post('/capture', exr);
  await post('/result', JSON.stringify({ renderer, timings, captureMs }));
}

main().catch((e) => post('/error', String(e && e.stack ? e.stack : e)).catch(() => {}));
