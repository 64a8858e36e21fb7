// backends/shaders/forward.frag (ohref-gles: shaders::kForwardFragment; WebGL: backends/webgl)
uniform vec3 u_cameraPosWorld;
uniform mat4 u_view;
uniform vec3 u_toLight[3];    // key, fill, rim
uniform vec3 u_radiance[3];
uniform int u_hasShadow;
uniform int u_pcfKernel;      // 0: 3x3, 1: 2x2, 2: 1x1
uniform mat4 u_lightViewProjection;
uniform highp sampler2D u_shadowMap;  // DEPTH_COMPONENT24, NEAREST, no compare
uniform int u_hasIbl;
uniform float u_maxReflectionLod;
uniform highp samplerCube u_irradiance;
uniform highp samplerCube u_prefiltered;
uniform highp sampler2D u_brdfLut;
uniform int u_sss;
uniform int u_doubleSided;
uniform int u_background;
layout(location = 0) out vec4 o_hdrColor;
layout(location = 1) out vec4 o_sssAccum;
layout(location = 2) out vec4 o_surface;  // view depth, skin mask, background mask

const float kPi = 3.14159265;

vec3 normalizeOrZero(vec3 v) {
    float len = sqrt(dot(v, v));
    return len > 0.0 ? v / len : v;
}
float schlickWeight(float cosTheta) {
    float x = clamp(1.0 - cosTheta, 0.0, 1.0);
    float x2 = x * x;
    return (x2 * x2) * x;
}
float distributionGGX(float NdotH, float roughness) {
    float a = roughness * roughness;
    float a2 = a * a;
    float NdotH2 = NdotH * NdotH;
    float denom = (NdotH2 * (a2 - 1.0)) + 1.0;
    denom = (kPi * denom) * denom;
    return a2 / denom;
}
float geometrySchlickGGX(float NdotX, float k) { return NdotX / ((NdotX * (1.0 - k)) + k); }
float geometrySmith(float NdotV, float NdotL, float roughness) {
    float r = roughness + 1.0;
    float k = (r * r) / 8.0;
    return geometrySchlickGGX(NdotL, k) * geometrySchlickGGX(NdotV, k);
}
vec3 fresnelSchlick(float cosTheta, vec3 F0) { return F0 + ((vec3(1.0) - F0) * schlickWeight(cosTheta)); }
vec3 fresnelSchlickRoughness(float cosTheta, vec3 F0, float roughness) {
    return F0 + ((max(vec3(1.0 - roughness), F0) - F0) * schlickWeight(cosTheta));
}
vec3 baseReflectivity(vec3 albedo, float metallic) { return (vec3(0.04) * (1.0 - metallic)) + (albedo * metallic); }

// shading/shadow.cpp pcfShadow: the tutorial's projCoords, bias, and the preset's taps.
float shadowAmount(vec3 posWorld, float NdotL) {
    mat4 m = u_lightViewProjection;
    vec4 clip = ((m[0] * posWorld.x + m[1] * posWorld.y) + m[2] * posWorld.z) + m[3];
    vec3 p = vec3(clip.x / clip.w, clip.y / clip.w, clip.z / clip.w) * 0.5 + 0.5;
    if (!(p.z <= 1.0)) return 0.0;
    if (!(p.x >= 0.0 && p.x <= 1.0 && p.y >= 0.0 && p.y <= 1.0)) return 0.0;
    float currentDepth = p.z;
    float bias = max(0.05 * (1.0 - NdotL), 0.005);
    int size = textureSize(u_shadowMap, 0).x;
    float shadowed = 0.0;
    if (u_pcfKernel == 0) {
        vec2 texelSize = 1.0 / vec2(textureSize(u_shadowMap, 0));
        for (int x = -1; x <= 1; ++x)
            for (int y = -1; y <= 1; ++y)
                shadowed += currentDepth - bias > texture(u_shadowMap, p.xy + vec2(x, y) * texelSize).r ? 1.0 : 0.0;
        return shadowed / 9.0;
    }
    if (u_pcfKernel == 1) {  // docs/algorithms.md §9.3: texels floor(u·W − 0.5) + {0, 1}, clamped
        ivec2 i0 = ivec2(floor(p.xy * float(size) - 0.5));
        for (int x = 0; x <= 1; ++x)
            for (int y = 0; y <= 1; ++y) {
                ivec2 t = clamp(i0 + ivec2(x, y), ivec2(0), ivec2(size - 1));
                shadowed += currentDepth - bias > texelFetch(u_shadowMap, t, 0).r ? 1.0 : 0.0;
            }
        return shadowed / 4.0;
    }
    return currentDepth - bias > texture(u_shadowMap, p.xy).r ? 1.0 : 0.0;
}

void main() {
    vec4 base = baseColor();
    if (u_alphaMask != 0 && base.a < u_alphaCutoff) discard;
    float roughness = u_roughness, metallic = u_metallic;
    if (u_hasTexture[1] != 0) {
        vec4 mr = sampleSlot(u_metallicRoughnessTexture, 1);
        roughness = roughness * mr.g;
        metallic = metallic * mr.b;
    }
    float ao = 1.0;
    if (u_hasTexture[3] != 0) ao = 1.0 + u_occlusionStrength * (sampleSlot(u_occlusionTexture, 3).r - 1.0);
    vec3 emissive = u_emissive;
    if (u_hasTexture[4] != 0) emissive = emissive * sampleSlot(u_emissiveTexture, 4).rgb;
    vec3 albedo = base.rgb;

    // The surface: interpolated normal (reversed on the back of a double-sided material), mapped.
    vec3 normal = normalizeOrZero(v_normal);
    if (u_doubleSided != 0 && !gl_FrontFacing) normal = -normal;
    vec4 tangent = v_tangent;
    vec3 n = normal;
    if (u_hasTexture[2] != 0 && tangent.w != 0.0) {
        vec4 t = sampleSlot(u_normalTexture, 2);
        float x = t.r * 2.0 - 1.0, y = t.g * 2.0 - 1.0;
        float z = sqrt(max(0.0, (1.0 - x * x) - y * y));
        vec3 tan = normalizeOrZero(tangent.xyz - normal * dot(normal, tangent.xyz));
        vec3 bit = cross(normal, tan) * tangent.w;
        n = normalizeOrZero((tan * (x * u_normalScale) + bit * (y * u_normalScale)) + normal * z);
    }
    vec3 v = normalizeOrZero(u_cameraPosWorld - v_posWorld);

    // Direct light: key (shadowed), fill, rim (shading/brdf.cpp cookTorrance).
    vec3 F0 = baseReflectivity(albedo, metallic);
    float NdotV = max(dot(n, v), 0.0);
    vec3 diffuse = vec3(0.0), specular = vec3(0.0);
    for (int i = 0; i < 3; ++i) {
        vec3 L = u_toLight[i];
        if (!(dot(n, L) > 0.0)) continue;
        vec3 radiance = u_radiance[i];
        if (i == 0 && u_hasShadow != 0) radiance = radiance * (1.0 - shadowAmount(v_posWorld, dot(normal, L)));
        vec3 H = normalize(v + L);
        float NdotL = max(dot(n, L), 0.0);
        float NDF = distributionGGX(max(dot(n, H), 0.0), roughness);
        float G = geometrySmith(NdotV, NdotL, roughness);
        vec3 F = fresnelSchlick(max(dot(H, v), 0.0), F0);
        vec3 numerator = (NDF * G) * F;
        float denominator = ((4.0 * NdotV) * NdotL) + 0.0001;
        vec3 spec = numerator / denominator;
        vec3 kD = (vec3(1.0) - F) * (1.0 - metallic);
        diffuse += (((kD * albedo) / kPi) * radiance) * NdotL;
        specular += (spec * radiance) * NdotL;
    }
    vec3 directDiffuse = diffuse * ao;

    // Split-sum IBL (shading/ibl.cpp ambientCombine); occlusion on its diffuse part.
    vec3 iblDiffuse = vec3(0.0), iblSpecular = vec3(0.0);
    if (u_hasIbl != 0) {
        vec3 R = reflect(-v, n);
        vec3 irradiance = texture(u_irradiance, n).rgb;
        vec3 prefiltered = textureLod(u_prefiltered, R, roughness * u_maxReflectionLod).rgb;
        vec2 brdf = texture(u_brdfLut, vec2(NdotV, roughness)).rg;
        vec3 Fr = fresnelSchlickRoughness(NdotV, F0, roughness);
        vec3 kD = (vec3(1.0) - Fr) * (1.0 - metallic);
        iblDiffuse = (kD * (irradiance * albedo)) * ao;
        iblSpecular = prefiltered * ((Fr * brdf.x) + vec3(brdf.y));
    }
    vec3 color = ((iblDiffuse + iblSpecular) + (directDiffuse + specular)) + emissive;
    // Saturated at the largest half before the RGBA16F stores, as ohref's store saturates finite
    // overflow (docs/algorithms.md §9.5): a GPU may store a value ≥ 65520 as Inf or, as SwiftShader
    // does, as NaN. The same bits everywhere below 65504.
    o_hdrColor = vec4(clamp(color, -65504.0, 65504.0), 1.0);
    o_sssAccum = u_sss != 0 ? vec4(clamp(directDiffuse + iblDiffuse, -65504.0, 65504.0), 0.0) : vec4(0.0);
    mat4 w = u_view;
    float viewDepth = -(((w[0][2] * v_posWorld.x + w[1][2] * v_posWorld.y) + w[2][2] * v_posWorld.z) + w[3][2]);
    o_surface = vec4(viewDepth, u_sss != 0 ? 1.0 : 0.0, u_background != 0 ? 1.0 : 0.0, 1.0);
}
