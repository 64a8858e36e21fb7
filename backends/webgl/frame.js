// backends/webgl/frame.js: the OpenHuman frame in WebGL 2, pass by pass, as
// backends/gles/gles_frame.cpp runs it (docs/gles.md has what each pass decides; docs/backends.md
// §5c what differs here). The shaders are the shared files of backends/shaders/; the data and the
// CPU-side uniforms are ohref-gles's export (webgl_export.h). Every pass writes a target of its
// own, so every buffer is captured after the frame; `timings` gets each pass's wall time, the GPU
// waited for with a 1×1 read-back (gl.finish() returns at once in Chromium).
import { Program, Format, makeTarget, makeMrtFramebuffer, bindTarget, drawFullscreen, checkGl, waitGpu, shaderText } from './gl.js';
import { GpuScene, bindMaterial, uploadIbl } from './scene.js';

export const kShaderFiles = [
  'skin.vert', 'skin.frag', 'geometry.vert', 'material_prologue.glsl', 'ids.frag', 'depth_only.frag', 'forward.frag',
  'fullscreen.vert', 'depth_copy.frag', 'sss_blur.frag', 'sss_composite.frag', 'bloom_bright.frag', 'kawase_down.frag',
  'kawase_up.frag', 'bloom_composite.frag', 'dof.frag', 'tonemap.frag', 'fxaa.frag', 'blit.frag',
];

// Diagnostic half-toward-zero (docs/backends.md 5c; off in the engine's frame, and not needed
// against ohref's swiftshader profile, which rounds as SwiftShader does): each fp16
// output rounded toward zero in the shader, as ohref's store rounds (docs/algorithms.md §9.5),
// so that the GPU's round-to-nearest store keeps it exactly. The shared shader is not edited: its
// main() is renamed and called from a main() that rounds the outputs afterwards.
const kTowardZero = `
float ohrefTowardZero(float x) {
    if (isinf(x) || isnan(x)) return x;
    float a = abs(x);
    if (a >= 65504.0) return sign(x) * 65504.0;
    if (a < 6.103515625e-05) return sign(x) * (floor(a * 16777216.0) / 16777216.0);  // subnormal halfs: steps of 2^-24
    return uintBitsToFloat(floatBitsToUint(x) & 0xFFFFE000u);  // 10 mantissa bits kept
}
vec4 ohrefTowardZero(vec4 v) { return vec4(ohrefTowardZero(v.x), ohrefTowardZero(v.y), ohrefTowardZero(v.z), ohrefTowardZero(v.w)); }
`;
function roundingHalfOutputs(text, outputs) {
  const renamed = text.replace(/\bvoid main\(\)/, 'void ohref_main()');
  if (renamed === text) throw new Error('half-toward-zero: no main()');
  return `${renamed}${kTowardZero}void main() {\n    ohref_main();\n${outputs.map((o) => `    ${o} = ohrefTowardZero(${o});\n`).join('')}}\n`;
}

export function makePrograms(gl, diagnostics = []) {
  const towardZero = diagnostics.includes('half-toward-zero');
  const frag = (text, outputs) => (towardZero && outputs.length ? roundingHalfOutputs(text, outputs) : text);
  const fs = (name, outputs = []) => new Program(gl, name, shaderText('fullscreen.vert'), frag(shaderText(name), outputs));
  return {
    explicitLod: diagnostics.includes('explicit-lod'),
    ids: new Program(gl, 'ids', shaderText('geometry.vert'), shaderText('material_prologue.glsl', 'ids.frag')),
    depthOnly: new Program(gl, 'shadow', shaderText('geometry.vert'), shaderText('depth_only.frag')),
    forward: new Program(gl, 'forward', shaderText('geometry.vert'),
      frag(shaderText('material_prologue.glsl', 'forward.frag'), ['o_hdrColor', 'o_sssAccum'])),
    depthCopy: fs('depth_copy.frag'), sssBlur: fs('sss_blur.frag', ['o_colour']), sssComposite: fs('sss_composite.frag', ['o_hdr']),
    bright: fs('bloom_bright.frag', ['o_bright']), down: fs('kawase_down.frag', ['o_colour']), up: fs('kawase_up.frag', ['o_colour']),
    bloomComposite: fs('bloom_composite.frag', ['o_hdr']), dof: fs('dof.frag', ['o_hdr']), tonemap: fs('tonemap.frag'),
    fxaa: fs('fxaa.frag'), blit: fs('blit.frag'),
  };
}

function timed(gl, timings, name, f) {
  const start = performance.now();
  const target = f();
  waitGpu(gl, target);
  checkGl(gl, name);
  timings.push({ pass: name, ms: performance.now() - start });
}

function drawGeometry(gl, program, scene, viewProjection, cull, material, explicitLod = false) {
  program.use();
  program.mat4('u_viewProjection', viewProjection);
  // ohref-gles's --snap-vertices stays off: SwiftShader snaps to 1/16 pixel after it anyway.
  program.vec2('u_snapSize', [0, 0]);
  program.float('u_snapSteps', 256);
  if (material) program.int('u_explicitLod', explicitLod ? 1 : 0);  // diagnostic explicit-lod
  gl.frontFace(gl.CCW);
  gl.cullFace(gl.BACK);
  for (const d of scene.draws) {
    if (cull && !d.doubleSided) gl.enable(gl.CULL_FACE);
    else gl.disable(gl.CULL_FACE);
    program.uint('u_firstTriangle', d.firstTriangle);
    if (material) bindMaterial(gl, program, d);
    gl.bindVertexArray(d.drawVao);
    if (d.indexed) gl.drawElements(gl.TRIANGLES, d.triangles * 3, gl.UNSIGNED_INT, 0);
    else gl.drawArrays(gl.TRIANGLES, 0, d.vertices);
  }
  gl.disable(gl.CULL_FACE);
  gl.bindVertexArray(null);
}

function unbindMaterialSamplers(gl) {
  for (let unit = 4; unit < 9; ++unit) gl.bindSampler(unit, null);
}

// A DEPTH_COMPONENT24 texture through a shader into R32F (WebGL cannot read depth back).
function copyDepth(gl, P, depthTexture, out) {
  bindTarget(gl, out);
  P.depthCopy.use();
  P.depthCopy.texture('u_depth', 0, gl.TEXTURE_2D, depthTexture);
  drawFullscreen(gl);
}

function sssPasses(gl, P, m, t, w, h) {
  t.sssHorizontal = makeTarget(gl, w, h, Format.Rgba16f);
  t.sssBlurred = makeTarget(gl, w, h, Format.Rgba16f);
  t.hdrSss = makeTarget(gl, w, h, Format.Rgba16f);
  const blur = P.sssBlur;
  blur.use();
  blur.vec4('u_kernel', m.sss.kernel);
  blur.int('u_taps', m.sss.taps);
  blur.float('u_sssWidth', m.sss.width);
  blur.float('u_d2pw', m.sss.d2pw);
  blur.texture('u_surface', 1, gl.TEXTURE_2D, t.surface.texture);
  const inputs = [t.sssAccum, t.sssHorizontal], outputs = [t.sssHorizontal, t.sssBlurred];
  for (let pass = 0; pass < 2; ++pass) {
    bindTarget(gl, outputs[pass]);
    blur.int('u_vertical', pass);
    blur.texture('u_colour', 0, gl.TEXTURE_2D, inputs[pass].texture);
    drawFullscreen(gl);
  }
  bindTarget(gl, t.hdrSss);
  const c = P.sssComposite;
  c.use();
  c.texture('u_hdr', 0, gl.TEXTURE_2D, t.hdrColor.texture);
  c.texture('u_accum', 1, gl.TEXTURE_2D, t.sssAccum.texture);
  c.texture('u_blurred', 2, gl.TEXTURE_2D, t.sssBlurred.texture);
  c.texture('u_surface', 3, gl.TEXTURE_2D, t.surface.texture);
  c.float('u_strength', m.sss.strength);
  drawFullscreen(gl);
  return t.hdrSss;
}

function kawase(gl, p, src, add, offset, dst) {
  bindTarget(gl, dst);
  p.use();
  p.texture('u_src', 0, gl.TEXTURE_2D, src.texture);
  p.texture('u_add', 1, gl.TEXTURE_2D, add ? add.texture : null);
  p.int('u_hasAdd', add ? 1 : 0);
  p.float('u_offset', offset);
  p.vec2('u_dstSize', [dst.width, dst.height]);
  drawFullscreen(gl);
}

function bloomPasses(gl, P, m, hdr, t, w, h) {
  const b = m.bloom;
  t.bright = makeTarget(gl, w, h, Format.Rgba16f);
  bindTarget(gl, t.bright);
  P.bright.use();
  P.bright.texture('u_hdr', 0, gl.TEXTURE_2D, hdr.texture);
  P.bright.float('u_threshold', b.threshold);
  drawFullscreen(gl);
  t.down = [];
  t.up = [];
  let above = t.bright;
  b.levels.forEach(([lw, lh], k) => {
    t.down[k] = makeTarget(gl, lw, lh, Format.Rgba16f);
    kawase(gl, P.down, above, null, b.offset, t.down[k]);
    above = t.down[k];
  });
  // U4 = L4 (a copy, as ohref's up[3]); U_k = Up(U_{k+1}) + L_k; bloom = Up(U1).
  const last = b.levels.length - 1;
  t.up[last] = makeTarget(gl, t.down[last].width, t.down[last].height, Format.Rgba16f);
  gl.bindFramebuffer(gl.READ_FRAMEBUFFER, t.down[last].fbo);
  gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, t.up[last].fbo);
  gl.blitFramebuffer(0, 0, t.down[last].width, t.down[last].height, 0, 0, t.up[last].width, t.up[last].height, gl.COLOR_BUFFER_BIT, gl.NEAREST);
  gl.bindFramebuffer(gl.READ_FRAMEBUFFER, null);
  gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, null);
  for (let k = last - 1; k >= 0; --k) {
    t.up[k] = makeTarget(gl, t.down[k].width, t.down[k].height, Format.Rgba16f);
    kawase(gl, P.up, t.up[k + 1], t.down[k], b.offset, t.up[k]);
  }
  t.bloom = makeTarget(gl, w, h, Format.Rgba16f);
  kawase(gl, P.up, t.up[0], null, b.offset, t.bloom);
  t.hdrBloom = makeTarget(gl, w, h, Format.Rgba16f);
  bindTarget(gl, t.hdrBloom);
  P.bloomComposite.use();
  P.bloomComposite.texture('u_hdr', 0, gl.TEXTURE_2D, hdr.texture);
  P.bloomComposite.texture('u_bloom', 1, gl.TEXTURE_2D, t.bloom.texture);
  P.bloomComposite.float('u_intensity', b.intensity);
  drawFullscreen(gl);
  return t.hdrBloom;
}

function dofPass(gl, P, m, hdr, t, w, h) {
  t.hdrDof = makeTarget(gl, w, h, Format.Rgba16f);
  bindTarget(gl, t.hdrDof);
  const p = P.dof, d = m.dof;
  p.use();
  p.vec3('u_spiral', d.spiral);
  p.float('u_focalDistance', d.focalDistance);
  p.float('u_focalRange', d.focalRange);
  p.float('u_maxBlur', d.maxBlur);
  p.float('u_clearDepth', d.clearDepth);
  p.texture('u_hdr', 0, gl.TEXTURE_2D, hdr.texture);
  p.texture('u_surface', 1, gl.TEXTURE_2D, t.surface.texture);
  drawFullscreen(gl);
  return t.hdrDof;
}

// The frame; returns its targets (for capture) and the timings.
export function renderFrame(gl, P, m, data) {
  const timings = [];
  const w = m.internalWidth, h = m.internalHeight;
  const t = {};
  let scene, ibl;
  timed(gl, timings, 'upload', () => {
    scene = new GpuScene(gl, m, data);
    ibl = uploadIbl(gl, data, m.ibl);
  });
  timed(gl, timings, 'skin', () => scene.skin());

  gl.enable(gl.DEPTH_TEST);
  gl.depthFunc(gl.LESS);
  const hasShadow = m.shadow !== null;
  timed(gl, timings, 'shadow', () => {
    if (!hasShadow) return null;
    const size = m.shadow.size;
    t.shadow = makeTarget(gl, size, size, Format.Depth24);
    bindTarget(gl, t.shadow);
    gl.clearBufferfv(gl.DEPTH, 0, [1]);
    drawGeometry(gl, P.depthOnly, scene, m.shadow.viewProjection, false, false);
    gl.disable(gl.DEPTH_TEST);
    t.shadowCopy = makeTarget(gl, size, size, Format.R32f);
    copyDepth(gl, P, t.shadow.texture, t.shadowCopy);
    gl.enable(gl.DEPTH_TEST);
    return t.shadowCopy;
  });

  timed(gl, timings, 'forward', () => {
    t.hdrColor = makeTarget(gl, w, h, Format.Rgba16f, true);
    t.sssAccum = makeTarget(gl, w, h, Format.Rgba16f);
    t.surface = makeTarget(gl, w, h, Format.Rgba32f);
    t.forwardFbo = makeMrtFramebuffer(gl, [t.hdrColor, t.sssAccum, t.surface], t.hdrColor.depth);
    gl.viewport(0, 0, w, h);
    // hdr_color to the clear colour, sss_accum to 0, the surface to "nothing drawn, background"
    // (view depth 0, skin 0, background 1), depth to 1.
    gl.clearBufferfv(gl.COLOR, 0, m.background);
    gl.clearBufferfv(gl.COLOR, 1, [0, 0, 0, 0]);
    gl.clearBufferfv(gl.COLOR, 2, [0, 0, 1, 0]);
    gl.clearBufferfv(gl.DEPTH, 0, [1]);
    const p = P.forward, f = m.forward;
    p.use();
    p.vec3('u_cameraPosWorld', f.cameraPosWorld);
    p.mat4('u_view', f.view);
    p.vec3('u_toLight', f.toLight);
    p.vec3('u_radiance', f.radiance);
    p.int('u_hasShadow', hasShadow ? 1 : 0);
    p.int('u_pcfKernel', f.pcfKernel);
    p.mat4('u_lightViewProjection', f.lightViewProjection);
    p.texture('u_shadowMap', 0, gl.TEXTURE_2D, hasShadow ? t.shadow.texture : null);
    p.int('u_hasIbl', 1);
    p.float('u_maxReflectionLod', ibl.prefilteredLevels - 1);
    p.texture('u_irradiance', 1, gl.TEXTURE_CUBE_MAP, ibl.irradiance);
    p.texture('u_prefiltered', 2, gl.TEXTURE_CUBE_MAP, ibl.prefiltered);
    p.texture('u_brdfLut', 3, gl.TEXTURE_2D, ibl.brdfLut);
    drawGeometry(gl, p, scene, m.viewProjection, true, true, P.explicitLod);
    gl.disable(gl.DEPTH_TEST);
    t.depthCopy = makeTarget(gl, w, h, Format.R32f);
    copyDepth(gl, P, t.hdrColor.depth, t.depthCopy);
    return t.depthCopy;
  });
  unbindMaterialSamplers(gl);

  // docs/pipeline.md §5.5–5.7; a pass the preset disables does not run.
  let hdr = t.hdrColor;
  if (m.runs.sss) timed(gl, timings, 'sss', () => (hdr = sssPasses(gl, P, m, t, w, h)));
  if (m.runs.bloom) timed(gl, timings, 'bloom', () => (hdr = bloomPasses(gl, P, m, hdr, t, w, h)));
  if (m.runs.dof) timed(gl, timings, 'dof', () => (hdr = dofPass(gl, P, m, hdr, t, w, h)));
  timed(gl, timings, 'tonemap', () => {
    t.ldrTonemap = makeTarget(gl, w, h, Format.Rgba8);
    bindTarget(gl, t.ldrTonemap);
    P.tonemap.use();
    P.tonemap.texture('u_hdr', 0, gl.TEXTURE_2D, hdr.texture);
    drawFullscreen(gl);
    return t.ldrTonemap;
  });
  let ldr = t.ldrTonemap;
  if (m.runs.fxaa) timed(gl, timings, 'fxaa', () => {
    t.ldrFxaa = makeTarget(gl, w, h, Format.Rgba8);
    bindTarget(gl, t.ldrFxaa);
    const p = P.fxaa, x = m.fxaa;
    p.use();
    p.int('u_steps', x.steps);
    p.floats('u_step', x.step);
    p.float('u_subpix', x.subpix);
    p.float('u_edgeThreshold', x.edgeThreshold);
    p.float('u_edgeThresholdMin', x.edgeThresholdMin);
    p.texture('u_ldr', 0, gl.TEXTURE_2D, t.ldrTonemap.texture);
    drawFullscreen(gl);
    ldr = t.ldrFxaa;
    return t.ldrFxaa;
  });
  timed(gl, timings, 'blit', () => {
    t.finalImage = makeTarget(gl, m.width, m.height, Format.Rgba8);
    bindTarget(gl, t.finalImage);
    P.blit.use();
    P.blit.texture('u_ldr', 0, gl.TEXTURE_2D, ldr.texture);
    P.blit.vec2('u_dstSize', [m.width, m.height]);
    drawFullscreen(gl);
    return t.finalImage;
  });
  gl.bindFramebuffer(gl.FRAMEBUFFER, null);
  return { targets: t, timings };
}

// --mode ids: unlit flat triangle IDs (ohref's source numbers) into R32UI, with the forward
// pass's culling, alpha test and depth test.
export function renderIds(gl, P, m, data) {
  const timings = [];
  const w = m.internalWidth, h = m.internalHeight;
  const t = {};
  let scene;
  timed(gl, timings, 'upload', () => { scene = new GpuScene(gl, m, data); });
  timed(gl, timings, 'skin', () => scene.skin());
  timed(gl, timings, 'raster', () => {
    t.ids = makeTarget(gl, w, h, Format.R32ui, true);
    bindTarget(gl, t.ids);
    gl.clearBufferuiv(gl.COLOR, 0, [0xffffffff, 0, 0, 0]);  // raster::kNoTriangle
    gl.clearBufferfv(gl.DEPTH, 0, [1]);
    gl.enable(gl.DEPTH_TEST);
    gl.depthFunc(gl.LESS);
    drawGeometry(gl, P.ids, scene, m.viewProjection, true, true);
    gl.disable(gl.DEPTH_TEST);
    t.depthCopy = makeTarget(gl, w, h, Format.R32f);
    copyDepth(gl, P, t.ids.depth, t.depthCopy);
    return t.depthCopy;
  });
  unbindMaterialSamplers(gl);
  gl.bindFramebuffer(gl.FRAMEBUFFER, null);
  return { targets: t, timings };
}
