// backends/webgl/scene.js: the exported draws on the GPU and their skinning by transform
// feedback, the counterpart of backends/gles/gpu_scene.cpp and gpu_ibl.cpp.
//
// Everything comes from `ohref-gles JOB --export-webgl DIR` (backends/gles/webgl_export.h):
// manifest.json and the arrays of data.bin it points into. The bind-pose stream is the 76-byte
// BindVertex of draw_data.h (position, normal, tangent, JOINTS_0 as uint, WEIGHTS_0, vertex index);
// the palette, morph and corner arrays are RGBA32F data textures read with texelFetch; material
// textures are ohref's decoded float mip levels, uploaded as RGBA32F where OES_texture_float_linear
// lets them be filtered (else RGBA16F), as ohref-gles does; the IBL cubes RGB16F and the LUT RG16F
// from ohref's float maps (every texel is already an fp16, so the upload is exact).
import { Program, shaderText, checkGl } from './gl.js';

const kBindBytes = 76;
const kPosedBytes = 40;  // position, normal, tangent: transform feedback's interleaved record

export function view(data, ref, Type = Float32Array) {
  return new Type(data, ref.offset, ref.bytes / Type.BYTES_PER_ELEMENT);
}

function dataTexture(gl, data, t) {
  const tex = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, tex);
  gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RGBA32F, t.width, t.height);
  gl.pixelStorei(gl.UNPACK_ALIGNMENT, 4);
  gl.texSubImage2D(gl.TEXTURE_2D, 0, 0, 0, t.width, t.height, gl.RGBA, gl.FLOAT, view(data, t.data));
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
  return tex;
}

function materialTexture(gl, data, t, floatLinear) {
  const tex = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, tex);
  const l0 = t.levels[0];
  gl.texStorage2D(gl.TEXTURE_2D, t.levels.length, floatLinear ? gl.RGBA32F : gl.RGBA16F, l0.width, l0.height);
  gl.pixelStorei(gl.UNPACK_ALIGNMENT, 4);
  // glTF's UV (0, 0) is the image's top-left and ohref reads row floor(v·H) from the top:
  // uploading row 0 first makes GL's t = v, the same texel.
  t.levels.forEach((l, i) => gl.texSubImage2D(gl.TEXTURE_2D, i, 0, 0, l.width, l.height, gl.RGBA, gl.FLOAT, view(data, l.data)));
  return tex;
}

function sampler(gl, s) {
  const id = gl.createSampler();
  // ohref's Wrap and Filter values are the GL enums, as glTF stores them.
  gl.samplerParameteri(id, gl.TEXTURE_WRAP_S, s.wrapS);
  gl.samplerParameteri(id, gl.TEXTURE_WRAP_T, s.wrapT);
  gl.samplerParameteri(id, gl.TEXTURE_MAG_FILTER, s.magFilter);
  gl.samplerParameteri(id, gl.TEXTURE_MIN_FILTER, s.minFilter);
  return id;
}

function cube(gl, data, c, mipmapped) {
  const tex = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_CUBE_MAP, tex);
  gl.texStorage2D(gl.TEXTURE_CUBE_MAP, c.levels, gl.RGB16F, c.size, c.size);
  gl.pixelStorei(gl.UNPACK_ALIGNMENT, 4);
  c.faces.forEach((levels, f) => levels.forEach((l, i) =>
    gl.texSubImage2D(gl.TEXTURE_CUBE_MAP_POSITIVE_X + f, i, 0, 0, l.size, l.size, gl.RGB, gl.FLOAT, view(data, l.data))));
  gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MIN_FILTER, mipmapped ? gl.LINEAR_MIPMAP_LINEAR : gl.LINEAR);
  gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
  gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MAX_LEVEL, c.levels - 1);
  for (const w of [gl.TEXTURE_WRAP_S, gl.TEXTURE_WRAP_T, gl.TEXTURE_WRAP_R]) gl.texParameteri(gl.TEXTURE_CUBE_MAP, w, gl.CLAMP_TO_EDGE);
  return tex;
}

export function uploadIbl(gl, data, ibl) {
  const lut = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, lut);
  gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RG16F, ibl.brdfLut.width, ibl.brdfLut.height);
  gl.texSubImage2D(gl.TEXTURE_2D, 0, 0, 0, ibl.brdfLut.width, ibl.brdfLut.height, gl.RG, gl.FLOAT, view(data, ibl.brdfLut.data));
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.LINEAR);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
  const out = {
    irradiance: cube(gl, data, ibl.irradiance, false),
    prefiltered: cube(gl, data, ibl.prefiltered, true),
    prefilteredLevels: ibl.prefiltered.levels,
    brdfLut: lut,
  };
  checkGl(gl, 'uploading the IBL maps');
  return out;
}

function floatAttribute(gl, index, size, stride, offset) {
  gl.enableVertexAttribArray(index);
  gl.vertexAttribPointer(index, size, gl.FLOAT, false, stride, offset);
}

export class GpuScene {
  constructor(gl, manifest, data) {
    this.gl = gl;
    const floatLinear = !!gl.getExtension('OES_texture_float_linear');
    this.skinProgram = new Program(gl, 'skin', shaderText('skin.vert'), shaderText('skin.frag'), ['v_position', 'v_normal', 'v_tangent']);
    this.feedback = gl.createTransformFeedback();
    const textures = manifest.textures.map((t) => materialTexture(gl, data, t, floatLinear));
    this.draws = manifest.draws.map((d) => {
      const draw = { ...d };
      draw.slotTexture = d.slots.map((s) => (s.texture >= 0 ? textures[s.texture] : null));
      draw.slotSampler = d.slots.map((s) => (s.texture >= 0 ? sampler(gl, s) : null));
      draw.paletteTexture = dataTexture(gl, data, d.palette);
      draw.morphTexture = dataTexture(gl, data, d.morphs);
      draw.cornerTexture = d.flat ? dataTexture(gl, data, d.corners) : null;
      draw.bindPose = gl.createBuffer();
      gl.bindBuffer(gl.ARRAY_BUFFER, draw.bindPose);
      gl.bufferData(gl.ARRAY_BUFFER, view(data, d.bind, Uint8Array), gl.STATIC_DRAW);
      draw.skinVao = gl.createVertexArray();
      gl.bindVertexArray(draw.skinVao);
      floatAttribute(gl, 0, 3, kBindBytes, 0);
      floatAttribute(gl, 1, 3, kBindBytes, 12);
      floatAttribute(gl, 2, 4, kBindBytes, 24);
      gl.enableVertexAttribArray(3);
      gl.vertexAttribIPointer(3, 4, gl.UNSIGNED_INT, kBindBytes, 40);
      floatAttribute(gl, 4, 4, kBindBytes, 56);
      gl.enableVertexAttribArray(5);
      gl.vertexAttribIPointer(5, 1, gl.INT, kBindBytes, 72);
      gl.bindVertexArray(null);
      draw.posed = gl.createBuffer();
      gl.bindBuffer(gl.ARRAY_BUFFER, draw.posed);
      gl.bufferData(gl.ARRAY_BUFFER, d.vertices * kPosedBytes, gl.DYNAMIC_COPY);
      draw.uvBuffer = gl.createBuffer();
      gl.bindBuffer(gl.ARRAY_BUFFER, draw.uvBuffer);
      gl.bufferData(gl.ARRAY_BUFFER, view(data, d.uvs), gl.STATIC_DRAW);
      gl.bindBuffer(gl.ARRAY_BUFFER, null);
      draw.drawVao = gl.createVertexArray();
      gl.bindVertexArray(draw.drawVao);
      gl.bindBuffer(gl.ARRAY_BUFFER, draw.posed);
      floatAttribute(gl, 0, 3, kPosedBytes, 0);
      floatAttribute(gl, 1, 3, kPosedBytes, 12);
      floatAttribute(gl, 2, 4, kPosedBytes, 24);
      gl.bindBuffer(gl.ARRAY_BUFFER, draw.uvBuffer);
      floatAttribute(gl, 3, 2, 16, 0);
      floatAttribute(gl, 4, 2, 16, 8);
      if (d.indexed) {
        draw.indexBuffer = gl.createBuffer();
        gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, draw.indexBuffer);
        gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, view(data, d.indices, Uint32Array), gl.STATIC_DRAW);
      }
      gl.bindVertexArray(null);
      gl.bindBuffer(gl.ARRAY_BUFFER, null);
      checkGl(gl, 'uploading a draw');
      return draw;
    });
  }

  // docs/pipeline.md §5.2 on the GPU: every draw's posed buffer, by transform feedback.
  skin() {
    const gl = this.gl, p = this.skinProgram;
    p.use();
    gl.enable(gl.RASTERIZER_DISCARD);
    gl.bindTransformFeedback(gl.TRANSFORM_FEEDBACK, this.feedback);
    for (const d of this.draws) {
      p.texture('u_palette', 0, gl.TEXTURE_2D, d.paletteTexture);
      p.texture('u_morphs', 1, gl.TEXTURE_2D, d.morphTexture);
      p.int('u_morphCount', d.morphCount);
      p.floats('u_morphWeights', d.morphWeights);
      p.ints('u_morphTargets', d.morphTargets);
      p.ints('u_morphChannels', d.morphChannels);
      p.int('u_vertexCount', d.primitiveVertices);
      p.int('u_morphFirst', d.morphFirst ? 1 : 0);
      p.texture('u_corners', 2, gl.TEXTURE_2D, d.cornerTexture);  // null unless flat: never read
      p.int('u_flat', d.flat ? 1 : 0);
      gl.bindVertexArray(d.skinVao);
      gl.bindBufferBase(gl.TRANSFORM_FEEDBACK_BUFFER, 0, d.posed);
      gl.beginTransformFeedback(gl.POINTS);
      gl.drawArrays(gl.POINTS, 0, d.vertices);
      gl.endTransformFeedback();
      gl.bindBufferBase(gl.TRANSFORM_FEEDBACK_BUFFER, 0, null);
    }
    gl.bindTransformFeedback(gl.TRANSFORM_FEEDBACK, null);
    gl.disable(gl.RASTERIZER_DISCARD);
    gl.bindVertexArray(null);
    checkGl(gl, 'skinning by transform feedback');
  }
}

const kSamplers = ['u_baseColorTexture', 'u_metallicRoughnessTexture', 'u_normalTexture', 'u_occlusionTexture', 'u_emissiveTexture'];

// The draw's material factors and textures (units 4…8), as the ids and forward shaders declare them.
export function bindMaterial(gl, program, d) {
  const m = d.material;
  program.vec4('u_baseColorFactor', m.baseColorFactor);
  program.float('u_metallic', m.metallic);
  program.float('u_roughness', m.roughness);
  program.vec3('u_emissive', m.emissive);
  program.float('u_normalScale', m.normalScale);
  program.float('u_occlusionStrength', m.occlusionStrength);
  program.int('u_alphaMask', d.alphaMask ? 1 : 0);
  program.float('u_alphaCutoff', d.alphaCutoff);
  program.int('u_sss', d.sss ? 1 : 0);
  program.int('u_doubleSided', d.doubleSided ? 1 : 0);
  program.int('u_background', d.background ? 1 : 0);
  const has = [], texCoord = [], transform = [], scale = [];
  d.slots.forEach((s, i) => {
    has.push(d.slotTexture[i] ? 1 : 0);
    texCoord.push(s.texCoord);
    transform.push(...s.transform);
    scale.push(...s.transformScale);
    const unit = 4 + i;
    gl.activeTexture(gl.TEXTURE0 + unit);
    gl.bindTexture(gl.TEXTURE_2D, d.slotTexture[i]);
    gl.bindSampler(unit, d.slotSampler[i]);
    program.int(kSamplers[i], unit);
  });
  program.ints('u_hasTexture', has);
  program.ints('u_texCoord', texCoord);
  program.vec4('u_texTransform', transform);
  program.vec2('u_texScale', scale);
}
