// backends/webgl/capture.js: read a WebGL 2 engine's buffers back and write them as ONE OpenEXR
// file with ohref's layer names, which `ohref diff capture.exr ohref.exr` compares pass by pass.
// It depends on nothing else of ohref and works with any WebGL 2 context (EXT_color_buffer_float
// for float attachments):
//
//   import { captureBuffers } from './capture.js';
//   const exr = captureBuffers(gl, [
//     { name: 'hdr_color', framebuffer: fbo, attachment: gl.COLOR_ATTACHMENT0, format: 'rgba16f' },
//     { name: 'depth', texture: depthTexture, width: w, height: h, format: 'depth24' },
//   ]);  // → Uint8Array, an EXR file
//
// Each entry names a layer (snake_case, ohref's buffer name) and how to read it:
//   'rgba16f' / 'rgb16f'  a float colour attachment read as RGBA/FLOAT (an fp16 read as float is
//                         exact), written as HALF R, G, B (, A): the stored bits;
//   'rgba8'               an RGBA8 attachment read as bytes, written as HALF code/255 (rounded to
//                         nearest even), which ohref's diff compares as codes;
//   'float' / 'mask'      channel `channel` (default 0) of a float attachment as FLOAT Y; a mask
//                         as 0/1;
//   'uint'                an R32UI attachment (RGBA_INTEGER/UNSIGNED_INT) as UINT Y;
//   'depth24'             a depth *texture* (WebGL cannot read depth back): copied by a shader
//                         into an R32F target, then each value rounded to its 24-bit code and
//                         written as FLOAT code/(2²⁴ − 1), ohref's window-z layer.
// Rows are flipped so that row 0 is the top (GL's row 0 is the bottom). Every layer is its own
// part of a multi-part scanline EXR (no compression), so layers of any size share one file; `ohref
// diff` finds a layer by name in any part.

// ---- float32 → half bits, round to nearest even (exact for a value that is a half) ----
const f32 = new Float32Array(1), u32 = new Uint32Array(f32.buffer);
export function halfBits(value) {
  f32[0] = value;
  const x = u32[0];
  const sign = (x >>> 16) & 0x8000;
  const exp = (x >>> 23) & 0xff, mant = x & 0x7fffff;
  if (exp === 0xff) return sign | 0x7c00 | (mant ? 0x200 | (mant >>> 13) : 0);  // Inf, NaN
  const e = exp - 127 + 15;
  if (e >= 0x1f) return sign | 0x7c00;  // overflow → Inf (round to nearest)
  if (e <= 0) {  // subnormal half or zero
    if (e < -10) return sign;
    const m = mant | 0x800000;
    const shift = 14 - e;
    let h = m >>> shift;
    const rem = m & ((1 << shift) - 1), half = 1 << (shift - 1);
    if (rem > half || (rem === half && (h & 1))) h += 1;
    return sign | h;
  }
  let h = (e << 10) | (mant >>> 13);
  const rem = mant & 0x1fff;
  if (rem > 0x1000 || (rem === 0x1000 && (h & 1))) h += 1;  // may carry into the exponent: right
  return sign | h;
}

// ---- the EXR writer ----
class Bytes {
  constructor() { this.chunks = []; this.length = 0; }
  push(u8) { this.chunks.push(u8); this.length += u8.length; }
  u8(v) { this.push(Uint8Array.of(v)); }
  i32(v) { const b = new Uint8Array(4); new DataView(b.buffer).setInt32(0, v, true); this.push(b); }
  u64(v) { const b = new Uint8Array(8); new DataView(b.buffer).setBigUint64(0, BigInt(v), true); this.push(b); }
  f32(v) { const b = new Uint8Array(4); new DataView(b.buffer).setFloat32(0, v, true); this.push(b); }
  str(s) { this.push(new TextEncoder().encode(s)); }
  cstr(s) { this.str(s); this.u8(0); }
  join() {
    const out = new Uint8Array(this.length);
    let o = 0;
    for (const c of this.chunks) { out.set(c, o); o += c.length; }
    return out;
  }
}

const kPixelType = { uint: 0, half: 1, float: 2 };
const kBytes = { uint: 4, half: 2, float: 4 };

function attribute(out, name, type, body) {
  out.cstr(name);
  out.cstr(type);
  const b = body.join();
  out.i32(b.length);
  out.push(b);
}

// layers: [{name, width, height, type: 'half'|'float'|'uint', channels: ['R', ...],
// data: Uint16Array|Float32Array|Uint32Array interleaved, row 0 on top}] → the EXR file's bytes.
export function writeExr(layers) {
  if (layers.length === 0) throw new Error('writeExr: no layers');
  const long = layers.some((l) => l.name.length + 2 > 31);
  // A multi-part file's parts share displayWindow (and pixelAspectRatio): the largest layer's.
  const displayW = Math.max(...layers.map((l) => l.width)), displayH = Math.max(...layers.map((l) => l.height));
  const headers = new Bytes();
  for (const l of layers) {
    if (!/^[a-z][a-z0-9_]*$/.test(l.name)) throw new Error(`writeExr: layer name ${l.name} is not snake_case`);
    const chans = l.channels.map((c, i) => ({ full: `${l.name}.${c}`, index: i })).sort((a, b) => (a.full < b.full ? -1 : 1));
    l.sorted = chans;
    const ch = new Bytes();
    for (const c of chans) {
      ch.cstr(c.full);
      ch.i32(kPixelType[l.type]);
      ch.u8(0); ch.u8(0); ch.u8(0); ch.u8(0);  // pLinear, reserved
      ch.i32(1); ch.i32(1);
    }
    ch.u8(0);
    attribute(headers, 'channels', 'chlist', ch);
    const u8 = (v) => { const b = new Bytes(); b.u8(v); return b; };
    attribute(headers, 'compression', 'compression', u8(0));
    const box = (w, h) => { const b = new Bytes(); b.i32(0); b.i32(0); b.i32(w - 1); b.i32(h - 1); return b; };
    attribute(headers, 'dataWindow', 'box2i', box(l.width, l.height));
    attribute(headers, 'displayWindow', 'box2i', box(displayW, displayH));
    attribute(headers, 'lineOrder', 'lineOrder', u8(0));
    const f = (v) => { const b = new Bytes(); b.f32(v); return b; };
    attribute(headers, 'pixelAspectRatio', 'float', f(1));
    const v2 = new Bytes(); v2.f32(0); v2.f32(0);
    attribute(headers, 'screenWindowCenter', 'v2f', v2);
    attribute(headers, 'screenWindowWidth', 'float', f(1));
    const s = (text) => { const b = new Bytes(); b.str(text); return b; };
    attribute(headers, 'name', 'string', s(l.name));
    attribute(headers, 'type', 'string', s('scanlineimage'));
    const i = (v) => { const b = new Bytes(); b.i32(v); return b; };
    attribute(headers, 'chunkCount', 'int', i(l.height));
    headers.u8(0);  // end of this part's header
  }
  headers.u8(0);  // end of the headers
  const head = new Bytes();
  head.i32(20000630);
  head.i32(2 | 0x1000 | (long ? 0x400 : 0));  // version 2, multi-part, long names
  head.push(headers.join());
  const tableBytes = layers.reduce((n, l) => n + 8 * l.height, 0);
  let offset = head.length + tableBytes;
  const table = new Bytes(), chunks = new Bytes();
  layers.forEach((l, part) => {
    const n = l.channels.length, bytes = kBytes[l.type];
    const lineBytes = l.width * n * bytes;
    for (let y = 0; y < l.height; ++y) {
      table.u64(offset);
      const line = new Uint8Array(lineBytes);
      const dv = new DataView(line.buffer);
      let o = 0;
      for (const c of l.sorted)
        for (let x = 0; x < l.width; ++x, o += bytes) {
          const v = l.data[(y * l.width + x) * n + c.index];
          if (l.type === 'half') dv.setUint16(o, v, true);
          else if (l.type === 'float') dv.setFloat32(o, v, true);
          else dv.setUint32(o, v, true);
        }
      chunks.i32(part); chunks.i32(y); chunks.i32(lineBytes);
      chunks.push(line);
      offset += 12 + lineBytes;
    }
  });
  head.push(table.join());
  head.push(chunks.join());
  return head.join();
}

// ---- reading the buffers back ----
let copyProgram = null;
function depthCopyProgram(gl) {
  if (copyProgram) return copyProgram;
  const vs = `#version 300 es
void main() { gl_Position = vec4(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0, 0.0, 1.0); }`;
  const fs = `#version 300 es
precision highp float;
uniform highp sampler2D u_depth;
out vec4 o;
void main() { o = vec4(texelFetch(u_depth, ivec2(gl_FragCoord.xy), 0).r, 0.0, 0.0, 1.0); }`;
  const p = gl.createProgram();
  for (const [type, src] of [[gl.VERTEX_SHADER, vs], [gl.FRAGMENT_SHADER, fs]]) {
    const s = gl.createShader(type);
    gl.shaderSource(s, src);
    gl.compileShader(s);
    if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(`capture depth copy: ${gl.getShaderInfoLog(s)}`);
    gl.attachShader(p, s);
  }
  gl.linkProgram(p);
  if (!gl.getProgramParameter(p, gl.LINK_STATUS)) throw new Error(`capture depth copy: ${gl.getProgramInfoLog(p)}`);
  copyProgram = p;
  return p;
}

// The depth texture's values as float32, through an R32F target (GL row order).
function readDepthTexture(gl, texture, width, height) {
  const target = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, target);
  gl.texStorage2D(gl.TEXTURE_2D, 1, gl.R32F, width, height);
  const fbo = gl.createFramebuffer();
  gl.bindFramebuffer(gl.FRAMEBUFFER, fbo);
  gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, target, 0);
  gl.viewport(0, 0, width, height);
  gl.disable(gl.DEPTH_TEST);
  gl.useProgram(depthCopyProgram(gl));
  gl.activeTexture(gl.TEXTURE0);
  gl.bindTexture(gl.TEXTURE_2D, texture);
  gl.uniform1i(gl.getUniformLocation(copyProgram, 'u_depth'), 0);
  gl.bindVertexArray(gl.createVertexArray());
  gl.drawArrays(gl.TRIANGLES, 0, 3);
  const out = new Float32Array(width * height * 4);
  gl.readPixels(0, 0, width, height, gl.RGBA, gl.FLOAT, out);
  gl.bindFramebuffer(gl.FRAMEBUFFER, null);
  gl.deleteFramebuffer(fbo);
  gl.deleteTexture(target);
  return out;
}

function readAttachment(gl, e, Type, format, type) {
  gl.bindFramebuffer(gl.READ_FRAMEBUFFER, e.framebuffer);
  gl.readBuffer(e.attachment ?? gl.COLOR_ATTACHMENT0);
  const out = new Type(e.width * e.height * 4);
  gl.readPixels(0, 0, e.width, e.height, format, type, out);
  gl.bindFramebuffer(gl.READ_FRAMEBUFFER, null);
  return out;
}

// GL rows (bottom first) of `channels` of every 4 → top-first rows of those channels.
function flip(src, width, height, channels, map) {
  const out = new (map.Type)(width * height * channels.length);
  for (let y = 0; y < height; ++y) {
    const from = (height - 1 - y) * width;
    for (let x = 0; x < width; ++x)
      channels.forEach((c, k) => { out[(y * width + x) * channels.length + k] = map.value(src[(from + x) * 4 + c]); });
  }
  return out;
}

const kRgba = [0, 1, 2, 3];

// entries: [{name, framebuffer, attachment, format, width, height, channel} or, for 'depth24',
// {name, texture, width, height}] → Uint8Array of one EXR file.
export function captureBuffers(gl, entries) {
  const layers = entries.map((e) => {
    const { name, width, height } = e;
    if (!(width > 0 && height > 0)) throw new Error(`capture ${name}: width and height are needed`);
    switch (e.format) {
      case 'rgba16f':
      case 'rgb16f': {
        const px = readAttachment(gl, e, Float32Array, gl.RGBA, gl.FLOAT);
        const channels = e.format === 'rgba16f' ? kRgba : [0, 1, 2];
        return { name, width, height, type: 'half', channels: ['R', 'G', 'B', 'A'].slice(0, channels.length),
          data: flip(px, width, height, channels, { Type: Uint16Array, value: halfBits }) };
      }
      case 'rgba8': {
        const px = readAttachment(gl, e, Uint8Array, gl.RGBA, gl.UNSIGNED_BYTE);
        const table = Array.from({ length: 256 }, (_, c) => halfBits(Math.fround(c / 255)));
        return { name, width, height, type: 'half', channels: ['R', 'G', 'B', 'A'],
          data: flip(px, width, height, kRgba, { Type: Uint16Array, value: (c) => table[c] }) };
      }
      case 'float':
      case 'mask': {
        const px = readAttachment(gl, e, Float32Array, gl.RGBA, gl.FLOAT);
        const value = e.format === 'mask' ? (v) => (v !== 0 ? 1 : 0) : (v) => v;
        return { name, width, height, type: 'float', channels: ['Y'],
          data: flip(px, width, height, [e.channel ?? 0], { Type: Float32Array, value }) };
      }
      case 'uint': {
        const px = readAttachment(gl, e, Uint32Array, gl.RGBA_INTEGER, gl.UNSIGNED_INT);
        return { name, width, height, type: 'uint', channels: ['Y'], data: flip(px, width, height, [0], { Type: Uint32Array, value: (v) => v }) };
      }
      case 'depth24': {
        const px = readDepthTexture(gl, e.texture, width, height);
        const code = (z) => (!(z > 0) ? 0 : z >= 1 ? 16777215 : Math.round(z * 16777215));
        return { name, width, height, type: 'float', channels: ['Y'],
          data: flip(px, width, height, [0], { Type: Float32Array, value: (z) => code(z) / 16777215 }) };
      }
      default: throw new Error(`capture ${name}: unknown format ${e.format}`);
    }
  });
  return writeExr(layers);
}
