// backends/webgl/gl.js: small WebGL 2 helpers, the counterparts of backends/gles/gl_util.cpp.
//
// Programs from the shared shader files (backends/shaders/, fetched by name), render targets of
// the formats the frame uses (RGBA16F, RGBA32F, RGBA8, R32F, R32UI, DEPTH_COMPONENT24; filtering
// LINEAR for RGBA16F and RGBA8, NEAREST otherwise; CLAMP_TO_EDGE), the forward pass's MRT
// framebuffer and the attribute-less full-screen triangle.

const sources = new Map();

// Fetches backends/shaders/<name> once (the page is served with /shaders/ beside /webgl/).
export async function loadShaders(base, names) {
  await Promise.all(names.map(async (name) => {
    if (sources.has(name)) return;
    const r = await fetch(`${base}/${name}`);
    if (!r.ok) throw new Error(`${base}/${name}: HTTP ${r.status}`);
    sources.set(name, await r.text());
  }));
}

export function shaderText(...names) {
  return names.map((n) => {
    if (!sources.has(n)) throw new Error(`shader ${n} not loaded`);
    return sources.get(n);
  }).join('');
}

function compile(gl, type, text, name) {
  const s = gl.createShader(type);
  gl.shaderSource(s, text);
  gl.compileShader(s);
  if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(`${name}: compile: ${gl.getShaderInfoLog(s)}`);
  return s;
}

export class Program {
  // vertex, fragment: shader text; feedback: interleaved transform-feedback varyings.
  constructor(gl, name, vertex, fragment, feedback = null) {
    this.gl = gl;
    this.name = name;
    const p = gl.createProgram();
    gl.attachShader(p, compile(gl, gl.VERTEX_SHADER, vertex, name));
    gl.attachShader(p, compile(gl, gl.FRAGMENT_SHADER, fragment, name));
    if (feedback) gl.transformFeedbackVaryings(p, feedback, gl.INTERLEAVED_ATTRIBS);
    gl.linkProgram(p);
    if (!gl.getProgramParameter(p, gl.LINK_STATUS)) throw new Error(`${name}: link: ${gl.getProgramInfoLog(p)}`);
    this.id = p;
    this.locations = new Map();
  }
  use() { this.gl.useProgram(this.id); }
  loc(name) {
    if (!this.locations.has(name)) this.locations.set(name, this.gl.getUniformLocation(this.id, name));
    return this.locations.get(name);
  }
  int(name, v) { this.gl.uniform1i(this.loc(name), v); }
  uint(name, v) { this.gl.uniform1ui(this.loc(name), v); }
  float(name, v) { this.gl.uniform1f(this.loc(name), v); }
  vec2(name, v) { this.gl.uniform2fv(this.loc(name), v); }
  vec3(name, v) { this.gl.uniform3fv(this.loc(name), v); }
  vec4(name, v) { this.gl.uniform4fv(this.loc(name), v); }
  floats(name, v) { this.gl.uniform1fv(this.loc(name), v); }
  ints(name, v) { this.gl.uniform1iv(this.loc(name), v); }
  mat4(name, m) { this.gl.uniformMatrix4fv(this.loc(name), false, m); }
  texture(name, unit, target, texture) {
    const gl = this.gl;
    gl.activeTexture(gl.TEXTURE0 + unit);
    gl.bindTexture(target, texture);
    gl.uniform1i(this.loc(name), unit);
  }
}

export const Format = { Rgba16f: 'rgba16f', Rgba32f: 'rgba32f', Rgba8: 'rgba8', R32f: 'r32f', R32ui: 'r32ui', Depth24: 'depth24' };

export function makeTarget(gl, width, height, format, withDepth = false) {
  const internal = {
    rgba16f: gl.RGBA16F, rgba32f: gl.RGBA32F, rgba8: gl.RGBA8, r32f: gl.R32F, r32ui: gl.R32UI, depth24: gl.DEPTH_COMPONENT24,
  }[format];
  const filterable = format === Format.Rgba16f || format === Format.Rgba8;
  const texture = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, texture);
  gl.texStorage2D(gl.TEXTURE_2D, 1, internal, width, height);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, filterable ? gl.LINEAR : gl.NEAREST);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, filterable ? gl.LINEAR : gl.NEAREST);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
  const fbo = gl.createFramebuffer();
  gl.bindFramebuffer(gl.FRAMEBUFFER, fbo);
  if (format === Format.Depth24) {
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.TEXTURE_2D, texture, 0);
    gl.drawBuffers([gl.NONE]);
  } else {
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, texture, 0);
  }
  let depth = null;
  if (withDepth) {
    depth = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, depth);
    gl.texStorage2D(gl.TEXTURE_2D, 1, gl.DEPTH_COMPONENT24, width, height);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.TEXTURE_2D, depth, 0);
  }
  if (gl.checkFramebufferStatus(gl.FRAMEBUFFER) !== gl.FRAMEBUFFER_COMPLETE)
    throw new Error(`framebuffer of a ${width}x${height} ${format} target is incomplete`);
  return { width, height, format, texture, depth, fbo };
}

export function makeMrtFramebuffer(gl, colours, depthTexture) {
  const fbo = gl.createFramebuffer();
  gl.bindFramebuffer(gl.FRAMEBUFFER, fbo);
  colours.forEach((t, i) => gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0 + i, gl.TEXTURE_2D, t.texture, 0));
  gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.TEXTURE_2D, depthTexture, 0);
  gl.drawBuffers(colours.map((_, i) => gl.COLOR_ATTACHMENT0 + i));
  if (gl.checkFramebufferStatus(gl.FRAMEBUFFER) !== gl.FRAMEBUFFER_COMPLETE) throw new Error("the forward pass's framebuffer is incomplete");
  return fbo;
}

export function bindTarget(gl, t) {
  gl.bindFramebuffer(gl.FRAMEBUFFER, t.fbo);
  gl.viewport(0, 0, t.width, t.height);
}

let emptyVao = null;
export function drawFullscreen(gl) {
  if (!emptyVao) emptyVao = gl.createVertexArray();
  gl.bindVertexArray(emptyVao);
  gl.drawArrays(gl.TRIANGLES, 0, 3);
}

// Throws when the context has a GL error, naming `what`.
export function checkGl(gl, what) {
  const e = gl.getError();
  if (e !== gl.NO_ERROR) throw new Error(`${what}: GL error 0x${e.toString(16)}`);
}

// Waits for the GPU: gl.finish() returns at once in Chromium, a 1×1 read-back does not.
const one = new Uint8Array(4);
export function waitGpu(gl, target) {
  if (target) gl.bindFramebuffer(gl.FRAMEBUFFER, target.fbo);
  if (target && target.format === Format.R32ui) gl.readPixels(0, 0, 1, 1, gl.RGBA_INTEGER, gl.UNSIGNED_INT, new Uint32Array(4));
  else if (target && target.format !== Format.Rgba8) gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.FLOAT, new Float32Array(4));
  else gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, one);
}
