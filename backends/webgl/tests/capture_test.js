// backends/webgl/tests/capture_test.js: the page of tests/webgl_capture_test.cpp. Hand-written
// 4×4 targets of every format capture.js reads (RGBA16F, RGBA8, RGBA32F, R32UI, a
// DEPTH_COMPONENT24 texture), each cleared to one value and its GL rows 0–1, columns 0–1 (the
// image's bottom-left quadrant: rows 2–3 top first) to another, captured into one EXR and POSTed
// to run.mjs (--page tests/capture_test.html). The C++ test holds the expected values.
import { captureBuffers } from '../capture.js';

function target(gl, internal, depth = false) {
  const tex = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, tex);
  gl.texStorage2D(gl.TEXTURE_2D, 1, internal, 4, 4);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
  const fbo = gl.createFramebuffer();
  gl.bindFramebuffer(gl.FRAMEBUFFER, fbo);
  gl.framebufferTexture2D(gl.FRAMEBUFFER, depth ? gl.DEPTH_ATTACHMENT : gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, tex, 0);
  if (depth) gl.drawBuffers([gl.NONE]);
  if (gl.checkFramebufferStatus(gl.FRAMEBUFFER) !== gl.FRAMEBUFFER_COMPLETE) throw new Error(`incomplete 0x${internal.toString(16)}`);
  return { tex, fbo };
}

// Clears the whole target with `all`, then the quadrant with `quad`, through `clear`.
function paint(gl, t, clear, all, quad) {
  gl.bindFramebuffer(gl.FRAMEBUFFER, t.fbo);
  gl.viewport(0, 0, 4, 4);
  clear(all);
  gl.enable(gl.SCISSOR_TEST);
  gl.scissor(0, 0, 2, 2);
  clear(quad);
  gl.disable(gl.SCISSOR_TEST);
}

async function main() {
  const gl = document.createElement('canvas').getContext('webgl2');
  if (!gl.getExtension('EXT_color_buffer_float')) throw new Error('EXT_color_buffer_float is missing');
  const f = (v) => gl.clearBufferfv(gl.COLOR, 0, v);
  const hdr = target(gl, gl.RGBA16F), ldr = target(gl, gl.RGBA8), surface = target(gl, gl.RGBA32F), ids = target(gl, gl.R32UI);
  const depth = target(gl, gl.DEPTH_COMPONENT24, true);
  // Halfs: ordinary, the largest, 2^-10, the smallest normal, the smallest subnormal.
  paint(gl, hdr, f, [0.25, 1.5, -3.0, 1.0], [65504, 0.0009765625, 6.103515625e-05, 5.960464477539063e-08]);
  paint(gl, ldr, f, [255 / 255, 128 / 255, 0, 64 / 255], [1 / 255, 2 / 255, 3 / 255, 250 / 255]);
  paint(gl, surface, f, [1.25, 1, 0, 0], [3500.5, 0, 1, 0]);
  paint(gl, ids, (v) => gl.clearBufferuiv(gl.COLOR, 0, v), [7, 0, 0, 0], [0xffffffff, 0, 0, 0]);
  paint(gl, depth, (v) => gl.clearBufferfv(gl.DEPTH, 0, [v]), 0.75, 0.3);
  const at = (name, t, format, extra = {}) =>
    ({ name, framebuffer: t.fbo, attachment: gl.COLOR_ATTACHMENT0, format, width: 4, height: 4, ...extra });
  const exr = captureBuffers(gl, [
    at('hdr_color', hdr, 'rgba16f'), at('sss_accum', hdr, 'rgb16f'), at('ldr_tonemap', ldr, 'rgba8'),
    at('view_depth', surface, 'float', { channel: 0 }), at('skin_mask', surface, 'mask', { channel: 1 }),
    at('background_mask', surface, 'mask', { channel: 2 }), at('triangle_id', ids, 'uint'),
    { name: 'depth', texture: depth.tex, width: 4, height: 4, format: 'depth24' },
  ]);
  await fetch('/capture', { method: 'POST', body: exr });
  await fetch('/result', { method: 'POST', body: JSON.stringify({ renderer: 'capture test' }) });
}

main().catch((e) => fetch('/error', { method: 'POST', body: String(e && e.stack ? e.stack : e) }));
