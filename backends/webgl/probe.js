// backends/webgl/probe.js: the implementation probe in WebGL 2 (docs/profiles.md), the port of
// backends/gles/probe.cpp runProbe with the same shaders (backends/shaders/probe_*). It POSTs the
// read-backs as JSON (the ProbeReadback fields, GL rows bottom first, NaN as null, ±INF as
// "inf"/"-inf") to /capture, for `ohref-gles --probe OUT.json --probe-from READBACK.json`, which
// classifies them with the same code as ohref-gles's own probe:
//   node run.mjs --page probe.html -o readback.json
import { loadShaders, shaderText, Program, drawFullscreen, checkGl } from './gl.js';

const kFiles = ['fullscreen.vert', 'probe_store.frag', 'probe_sample.frag', 'probe_geometry.vert', 'probe_geometry.frag', 'probe_depth.frag'];

function target(gl, w, h, internal, withDepth = false) {
  const colour = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, colour);
  gl.texStorage2D(gl.TEXTURE_2D, 1, internal, w, h);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
  const fbo = gl.createFramebuffer();
  gl.bindFramebuffer(gl.FRAMEBUFFER, fbo);
  gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, colour, 0);
  if (withDepth) {
    const depth = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, depth);
    gl.texStorage2D(gl.TEXTURE_2D, 1, gl.DEPTH_COMPONENT24, w, h);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.TEXTURE_2D, depth, 0);
  }
  if (gl.checkFramebufferStatus(gl.FRAMEBUFFER) !== gl.FRAMEBUFFER_COMPLETE) throw new Error(`probe: incomplete target 0x${internal.toString(16)}`);
  gl.viewport(0, 0, w, h);
  return { fbo, w, h };
}

function readFloats(gl, t) {
  const v = new Float32Array(t.w * t.h * 4);
  gl.bindFramebuffer(gl.FRAMEBUFFER, t.fbo);
  gl.readPixels(0, 0, t.w, t.h, gl.RGBA, gl.FLOAT, v);
  checkGl(gl, 'probe read-back (float)');
  return v;
}

function readBytes(gl, t) {
  const v = new Uint8Array(t.w * t.h * 4);
  gl.bindFramebuffer(gl.FRAMEBUFFER, t.fbo);
  gl.readPixels(0, 0, t.w, t.h, gl.RGBA, gl.UNSIGNED_BYTE, v);
  checkGl(gl, 'probe read-back (bytes)');
  return v;
}

const channelR = (rgba) => Array.from({ length: rgba.length / 4 }, (_, i) => rgba[4 * i]);
// JSON has no NaN or INF: null and "inf"/"-inf", as probe.cpp reads them.
const json = (v) => (Number.isNaN(v) ? null : v === Infinity ? 'inf' : v === -Infinity ? '-inf' : v);

let emptyVao = null;
function drawArrays(gl, count) {
  if (!emptyVao) emptyVao = gl.createVertexArray();
  gl.bindVertexArray(emptyVao);
  gl.drawArrays(gl.TRIANGLES, 0, count);
}

function texture(gl, internal, format, type, texels, filter, width) {
  const t = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, t);
  gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
  gl.texImage2D(gl.TEXTURE_2D, 0, internal, width, 1, 0, format, type, texels);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, filter);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, filter);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
  checkGl(gl, 'probe texture');
  return t;
}

function sampleTest(gl, program, tex, test) {
  const t = target(gl, 256, 1, gl.RGBA32F);
  program.use();
  program.int('u_test', test);
  program.texture('u_texture', 0, gl.TEXTURE_2D, tex);
  drawFullscreen(gl);
  return channelR(readFloats(gl, t));
}

async function main() {
  const gl = document.createElement('canvas').getContext('webgl2', { antialias: false });
  if (!gl) throw new Error('no WebGL 2 context');
  if (!gl.getExtension('EXT_color_buffer_float')) throw new Error('EXT_color_buffer_float is missing');
  const floatLinear = gl.getExtension('OES_texture_float_linear') !== null;
  const info = gl.getExtension('WEBGL_debug_renderer_info');
  const p = {};
  p.renderer = `${info ? gl.getParameter(info.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER)} / ${gl.getParameter(gl.VERSION)} / ${navigator.userAgent.match(/Chrome\/[0-9.]+/)?.[0] ?? navigator.userAgent}`;
  p.subPixelBitsQuery = gl.getParameter(gl.SUBPIXEL_BITS);
  await loadShaders('/shaders', kFiles);
  gl.disable(gl.DEPTH_TEST);
  gl.disable(gl.BLEND);

  const store = new Program(gl, 'probe_store', shaderText('fullscreen.vert'), shaderText('probe_store.frag'));
  let t = target(gl, 16, 1, gl.RGBA16F);
  store.use(); store.int('u_test', 0); drawFullscreen(gl);
  p.halfStore = channelR(readFloats(gl, t)).map(json);
  t = target(gl, 8, 1, gl.RGBA8);
  store.use(); store.int('u_test', 1); drawFullscreen(gl);
  p.unorm8Store = channelR(readBytes(gl, t));

  const geometry = new Program(gl, 'probe_geometry', shaderText('probe_geometry.vert'), shaderText('probe_geometry.frag'));
  t = target(gl, 8, 8, gl.RGBA32F);
  gl.clearColor(0, 0, 0, 0); gl.clear(gl.COLOR_BUFFER_BIT);
  geometry.use(); geometry.int('u_test', 0); drawArrays(gl, 36);
  let v = readFloats(gl, t);
  p.coverage = Array.from({ length: 6 }, (_, row) => (v[4 * row * 8 + 3] === 1 ? 1 : 0));
  t = target(gl, 8, 8, gl.RGBA32F);
  gl.clearColor(0, 0, 0, 0); gl.clear(gl.COLOR_BUFFER_BIT);
  geometry.use(); geometry.int('u_test', 1); drawArrays(gl, 3);
  v = readFloats(gl, t);
  p.interpolation = [];
  for (let i = 0; i < 64; ++i) {
    const covered = v[4 * i + 3] === 1;
    p.interpolation.push(covered ? json(v[4 * i]) : null, covered ? json(v[4 * i + 1]) : null);
  }

  const depth = new Program(gl, 'probe_depth', shaderText('probe_geometry.vert'), shaderText('probe_depth.frag'));
  t = target(gl, 8, 1, gl.RGBA8, true);
  gl.enable(gl.DEPTH_TEST); gl.depthFunc(gl.LESS); gl.depthMask(true);
  gl.clearColor(0, 0, 0, 0); gl.clearDepth(1); gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
  depth.use(); depth.int('u_test', 2);
  for (const pass of [0, 1]) { depth.int('u_pass', pass); drawArrays(gl, 6); }
  gl.disable(gl.DEPTH_TEST);
  p.depthColumns = channelR(readBytes(gl, t)).map((c) => (c === 255 ? 1 : 0));

  const sample = new Program(gl, 'probe_sample', shaderText('fullscreen.vert'), shaderText('probe_sample.frag'));
  const rgba8 = texture(gl, gl.RGBA8, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array([0, 0, 0, 255, 255, 255, 255, 255]), gl.LINEAR, 2);
  p.filterRgba8 = sampleTest(gl, sample, rgba8, 0).map(json);
  const ones = new Float32Array([0, 0, 0, 1, 1, 1, 1, 1]);
  p.filterRgba16f = sampleTest(gl, sample, texture(gl, gl.RGBA16F, gl.RGBA, gl.FLOAT, ones, gl.LINEAR, 2), 0).map(json);
  p.filterRgba32f = floatLinear ? sampleTest(gl, sample, texture(gl, gl.RGBA32F, gl.RGBA, gl.FLOAT, ones, gl.LINEAR, 2), 0).map(json) : [];
  const codes = new Uint8Array(256 * 4);
  for (let i = 0; i < 256; ++i) { codes[4 * i] = codes[4 * i + 1] = codes[4 * i + 2] = i; codes[4 * i + 3] = 255; }
  p.srgbDecode = sampleTest(gl, sample, texture(gl, gl.SRGB8_ALPHA8, gl.RGBA, gl.UNSIGNED_BYTE, codes, gl.NEAREST, 256), 1).map(json);
  checkGl(gl, 'probe');

  await fetch('/capture', { method: 'POST', body: JSON.stringify(p) });
  await fetch('/result', { method: 'POST', body: JSON.stringify({ renderer: p.renderer }) });
}

main().catch((e) => fetch('/error', { method: 'POST', body: String(e && e.stack ? e.stack : e) }));
