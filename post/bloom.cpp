#include "post/bloom.h"

#include "post/half_simd.h"
#include "shading/color.h"
#include "raster/check.h"
#include "raster/parallel.h"

#include <tbb/blocked_range.h>
#include <tbb/partitioner.h>

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <utility>
#include <vector>

namespace ohref::post {

namespace {

using raster::Half;
using raster::ImageView;
using raster::Rgba16f;

// The bloom passes' size checks (OHREF_CHECK's failure, raster/check.h), with the sizes in the
// message and the caller's file and line (__builtin_FILE and __builtin_LINE as default arguments:
// GCC and clang 14 both have them, clang 14 has no std::source_location).
void checkSameSize(const char* what, int w0, int h0, int w1, int h1, const char* file = __builtin_FILE(),
                   int line = __builtin_LINE()) {
    if (w0 == w1 && h0 == h1) return;
    char message[160];
    std::snprintf(message, sizeof message, "bloom: %s: %dx%d vs %dx%d (expected the same size)", what, w0, h0, w1, h1);
    ohref::checkFailed("w0 == w1 && h0 == h1", file, line, message);
}

void checkNotEmpty(const char* what, int w, int h, const char* file = __builtin_FILE(), int line = __builtin_LINE()) {
    if (w >= 1 && h >= 1) return;
    char message[160];
    std::snprintf(message, sizeof message, "bloom: %s is %dx%d (expected at least 1x1)", what, w, h);
    ohref::checkFailed("w >= 1 && h >= 1", file, line, message);
}

// Runs rowFn(y) for every row: ohref::parallelRows, fixed chunks of ohref::kRowsPerTask rows.
template <class RowFn>
void forEachRow(int height, const RowFn& rowFn) {
    ohref::parallelRows(height, rowFn);
}

// Four float32 lanes, r g b a (GCC's and clang's vector extension). Each lane's +, × and ÷ is the
// IEEE float32 operation the per-channel code would do (never contracted: -ffp-contract=off), so
// the taps give the same bits as glm::vec4 arithmetic, four channels at a time.
typedef float Float4 __attribute__((vector_size(16)));

Float4 load4(const Rgba16f& p) {
    return Float4{p.r.toFloat(), p.g.toFloat(), p.b.toFloat(), p.a.toFloat()};
}

// A row of RGBA16F render-target stores (docs/algorithms.md §7.7, §9.5): the float32 results of a
// row, narrowed by the vector store (post/half_simd.h: raster::Half::fromFloat's bits, every rule).
void storeRow(const std::vector<Float4>& row, Rgba16f* out) {
    storeHalfRow(reinterpret_cast<const float*>(row.data()), &out[0].r.bits, 4 * row.size());
}

// A level being read, widened to float32 once per pass: every half is a float32, so the taps read
// the same values as from the fp16 texels, without converting each texel 8 to 20 times. Its
// pages come from raster::allocatePixels like every image's (huge pages: a few page faults for
// the 33 MB copy of a 1080p bright pass instead of eight thousand).
struct FloatTexture {
    raster::PixelVector<Float4> texels;  // the images' allocator: huge pages for a 1080p level
    int width = 0;
    int height = 0;

    explicit FloatTexture(ImageView<const Rgba16f> src)
        : texels(static_cast<std::size_t>(src.width) * src.height), width(src.width), height(src.height) {
        static_assert(sizeof(Float4) == 4 * sizeof(float) && sizeof(Rgba16f) == 4 * sizeof(std::uint16_t));
        forEachRow(height, [&](int y) {
            const Rgba16f* in = src.row(y).data();
            Float4* out = texels.data() + static_cast<std::size_t>(y) * width;
            loadHalfRow(&in[0].r.bits, reinterpret_cast<float*>(out), 4 * static_cast<std::size_t>(width));
        });
    }
    const Float4* row(int y) const { return texels.data() + static_cast<std::size_t>(y) * width; }
};

// One axis of a LINEAR, CLAMP_TO_EDGE fetch (docs/algorithms.md §7.5): x = u·W − 0.5, i0 = floor(x),
// α = x − i0, texels clamp(i0, 0, W − 1) and clamp(i0 + 1, 0, W − 1) with weights 1 − α and α
// (float32, without the 8-bit quantization of some GPUs, §9.10). A tap's x depends on the column
// only and its y on the row only, so each is computed once per column or row, not per tap.
struct AxisTap {
    int i0, i1;
    float w0, w1;  // 1 − α, α
};

AxisTap axisTap(float u, int size) {
    const float x = (u * static_cast<float>(size)) - 0.5f;
    const float f = std::floor(x);
    const float alpha = x - f;
    const int i = static_cast<int>(f);
    return {std::clamp(i, 0, size - 1), std::clamp(i + 1, 0, size - 1), 1.0f - alpha, alpha};
}

// The bilinear blend mix(mix(t00, t10, α), mix(t01, t11, α), β), mix(a, b, t) = a·(1 − t) + b·t.
Float4 bilinear(const FloatTexture& src, const AxisTap& tx, const AxisTap& ty) {
    const Float4* r0 = src.row(ty.i0);
    const Float4* r1 = src.row(ty.i1);
    const Float4 top = (r0[tx.i0] * tx.w0) + (r0[tx.i1] * tx.w1);
    const Float4 bottom = (r1[tx.i0] * tx.w0) + (r1[tx.i1] * tx.w1);
    return (top * ty.w0) + (bottom * ty.w1);
}

// docs/algorithms.md §3.1 and §9.2: the halfpixel of the texture being read, h = offset·(0.5/W, 0.5/H).
glm::vec2 halfpixel(ImageView<const Rgba16f> src, float offset) {
    return offset * glm::vec2(0.5f / static_cast<float>(src.width), 0.5f / static_cast<float>(src.height));
}

// The destination's texel-centre coordinate on one axis, (i + 0.5)/size.
float texelCentre(int i, int size) {
    return (static_cast<float>(i) + 0.5f) / static_cast<float>(size);
}

// The fetches of one axis at the destination's texel centre u plus each tap offset: index 0 is
// u + 0, then u − 2h, u + 2h, u − h, u + h (u − d and u + (−d) are the same IEEE operation).
enum Offset { kCentre, kMinus2, kPlus2, kMinus1, kPlus1, kOffsets };

struct AxisTaps {
    AxisTap at[kOffsets];
};

AxisTaps axisTaps(float u, float h, int size) {
    const float h2 = 2.0f * h;
    return {{axisTap(u + 0.0f, size), axisTap(u + (-h2), size), axisTap(u + h2, size), axisTap(u + (-h), size),
             axisTap(u + h, size)}};
}

// Every column's taps of a destination row (the same for all rows).
std::vector<AxisTaps> columnTaps(int dstWidth, float h, int srcWidth) {
    std::vector<AxisTaps> columns(static_cast<std::size_t>(dstWidth));
    for (int x = 0; x < dstWidth; ++x) columns[static_cast<std::size_t>(x)] = axisTaps(texelCentre(x, dstWidth), h, srcWidth);
    return columns;
}

// docs/algorithms.md §3.1 Up, before the store: the axis taps at ±2h (weight 1), then the diagonal
// taps at (±h.x, ±h.y) (weight 2), summed in the order §3.1 writes them, divided by 12. (KWin's
// shader interleaves axis and diagonal taps around the circle; the engine's shader is not in the
// spec, so §3.1's grouping is the reference. The orders differ by float32 round-off only.)
Float4 kawaseUpTaps(const FloatTexture& texture, const AxisTaps& tx, const AxisTaps& ty) {
    Float4 axis = bilinear(texture, tx.at[kMinus2], ty.at[kCentre]);
    axis += bilinear(texture, tx.at[kPlus2], ty.at[kCentre]);
    axis += bilinear(texture, tx.at[kCentre], ty.at[kPlus2]);
    axis += bilinear(texture, tx.at[kCentre], ty.at[kMinus2]);
    Float4 diagonal = bilinear(texture, tx.at[kMinus1], ty.at[kPlus1]);
    diagonal += bilinear(texture, tx.at[kPlus1], ty.at[kPlus1]);
    diagonal += bilinear(texture, tx.at[kPlus1], ty.at[kMinus1]);
    diagonal += bilinear(texture, tx.at[kMinus1], ty.at[kMinus1]);
    return (axis + (2.0f * diagonal)) / 12.0f;
}

// Resizes img to w × h unless it already has that size (its pixels are then overwritten).
void ensureSize(raster::Image<Rgba16f>& img, int w, int h) {
    if (img.width != w || img.height != h) img = raster::Image<Rgba16f>(w, h);
}

void checkLevel(int level) { OHREF_CHECK(level >= 1 && level <= kBloomLevels, "bloom: a level of the chain, 1..4"); }

}  // namespace

// docs/algorithms.md §9.2: offset = 1 + 2·radius.
float bloomOffset(float radius) {
    return 1.0f + (2.0f * radius);
}

// docs/algorithms.md §9.2 and docs/pipeline.md §5.5: Rec.709 luminance of the linear colour, kept when it
// exceeds the threshold (strictly greater; a NaN luminance is not greater, so it gives black).
void bloomBrightPass(float threshold, ImageView<const Rgba16f> src, ImageView<Rgba16f> dst) {
    checkSameSize("bright pass", src.width, src.height, dst.width, dst.height);
    forEachRow(src.height, [&](int y) {
        const Rgba16f* in = src.row(y).data();
        Rgba16f* out = dst.row(y).data();
        for (int x = 0; x < src.width; ++x) {
            const glm::vec3 c(in[x].r.toFloat(), in[x].g.toFloat(), in[x].b.toFloat());
            out[x] = shading::luminanceRec709(c) > threshold ? in[x] : Rgba16f{};
        }
    });
}

// docs/algorithms.md §3.1 Down (Bjørge 2015; KWin's blur shader order): 4·centre, then the diagonals
// −h, +h, (h.x, −h.y), (−h.x, h.y), divided by 8. With a 2:1 ratio and offset 1 this is a 2×2 box.
void kawaseDown(ImageView<const Rgba16f> src, float offset, ImageView<Rgba16f> dst) {
    checkNotEmpty("down source", src.width, src.height);
    const glm::vec2 h = halfpixel(src, offset);
    const FloatTexture texture(src);
    const std::vector<AxisTaps> columns = columnTaps(dst.width, h.x, src.width);
    forEachRow(dst.height, [&](int y) {
        const AxisTaps ty = axisTaps(texelCentre(y, dst.height), h.y, src.height);
        std::vector<Float4> row(static_cast<std::size_t>(dst.width));
        for (int x = 0; x < dst.width; ++x) {
            const AxisTaps& tx = columns[static_cast<std::size_t>(x)];
            Float4 sum = bilinear(texture, tx.at[kCentre], ty.at[kCentre]) * 4.0f;
            sum += bilinear(texture, tx.at[kMinus1], ty.at[kMinus1]);
            sum += bilinear(texture, tx.at[kPlus1], ty.at[kPlus1]);
            sum += bilinear(texture, tx.at[kPlus1], ty.at[kMinus1]);
            sum += bilinear(texture, tx.at[kMinus1], ty.at[kPlus1]);
            row[static_cast<std::size_t>(x)] = sum / 8.0f;
        }
        storeRow(row, dst.row(y).data());
    });
}

// docs/algorithms.md §3.1 Up (Bjørge 2015), stored once.
void kawaseUp(ImageView<const Rgba16f> src, float offset, ImageView<Rgba16f> dst) {
    checkNotEmpty("up source", src.width, src.height);
    const glm::vec2 h = halfpixel(src, offset);
    const FloatTexture texture(src);
    const std::vector<AxisTaps> columns = columnTaps(dst.width, h.x, src.width);
    forEachRow(dst.height, [&](int y) {
        const AxisTaps ty = axisTaps(texelCentre(y, dst.height), h.y, src.height);
        std::vector<Float4> row(static_cast<std::size_t>(dst.width));
        for (int x = 0; x < dst.width; ++x) row[static_cast<std::size_t>(x)] = kawaseUpTaps(texture, columns[static_cast<std::size_t>(x)], ty);
        storeRow(row, dst.row(y).data());
    });
}

// docs/algorithms.md §3.2 step 3 and §9.2, the additive chain: U_k = Up(U_{k+1}) + L_k. The sum is
// formed in float32 and rounded to fp16 once, as a shader that reads L_k and returns the sum does.
void kawaseUpAdd(ImageView<const Rgba16f> src, float offset, ImageView<const Rgba16f> add,
                 ImageView<Rgba16f> dst) {
    checkNotEmpty("up source", src.width, src.height);
    checkSameSize("up addend", add.width, add.height, dst.width, dst.height);
    const glm::vec2 h = halfpixel(src, offset);
    const FloatTexture texture(src);
    const std::vector<AxisTaps> columns = columnTaps(dst.width, h.x, src.width);
    forEachRow(dst.height, [&](int y) {
        const AxisTaps ty = axisTaps(texelCentre(y, dst.height), h.y, src.height);
        const Rgba16f* level = add.row(y).data();
        std::vector<Float4> row(static_cast<std::size_t>(dst.width));
        for (int x = 0; x < dst.width; ++x)
            row[static_cast<std::size_t>(x)] = kawaseUpTaps(texture, columns[static_cast<std::size_t>(x)], ty) + load4(level[x]);
        storeRow(row, dst.row(y).data());
    });
}

// hdr.rgb + intensity·bloom.rgb in float32, one fp16 store; alpha is hdrIn's bits. Each pixel
// is read then written by the same iteration, so hdrOut may alias hdrIn.
void bloomComposite(float intensity, ImageView<const Rgba16f> hdrIn, ImageView<const Rgba16f> glowIn,
                    ImageView<Rgba16f> hdrOut) {
    checkSameSize("hdrIn vs hdrOut", hdrIn.width, hdrIn.height, hdrOut.width, hdrOut.height);
    checkSameSize("hdrIn vs bloom", hdrIn.width, hdrIn.height, glowIn.width, glowIn.height);
    forEachRow(hdrIn.height, [&](int y) {
        const Rgba16f* in = hdrIn.row(y).data();
        const Rgba16f* glow = glowIn.row(y).data();
        Rgba16f* out = hdrOut.row(y).data();
        std::vector<Float4> row(static_cast<std::size_t>(hdrIn.width));
        for (int x = 0; x < hdrIn.width; ++x) {
            const Float4 c = load4(in[x]), b = load4(glow[x]);
            row[static_cast<std::size_t>(x)] = Float4{c[0] + (intensity * b[0]), c[1] + (intensity * b[1]),
                                                      c[2] + (intensity * b[2]), 0.0f};
        }
        // alpha is hdrIn's bits, not a store of them (a flushing store rule would change a subnormal)
        std::vector<Half> alpha(static_cast<std::size_t>(hdrIn.width));
        for (int x = 0; x < hdrIn.width; ++x) alpha[static_cast<std::size_t>(x)] = in[x].a;
        storeRow(row, out);
        for (int x = 0; x < hdrIn.width; ++x) out[x].a = alpha[static_cast<std::size_t>(x)];
    });
}

void bloomBrightStep(float threshold, ImageView<const Rgba16f> hdrIn, BloomScratch& scratch) {
    ensureSize(scratch.bright, hdrIn.width, hdrIn.height);
    bloomBrightPass(threshold, hdrIn, scratch.bright.view());
}

void bloomDownStep(int level, float offset, BloomScratch& scratch) {
    checkLevel(level);
    const raster::Image<Rgba16f>& above = level == 1 ? scratch.bright : scratch.down[level - 2];
    raster::Image<Rgba16f>& out = scratch.down[level - 1];
    ensureSize(out, bloomLevelSize(above.width), bloomLevelSize(above.height));
    kawaseDown(above.view(), offset, out.view());
}

void bloomUpStep(int level, float offset, BloomScratch& scratch) {
    checkLevel(level);
    const raster::Image<Rgba16f>& down = scratch.down[level - 1];
    raster::Image<Rgba16f>& out = scratch.up[level - 1];
    if (level == kBloomLevels) {
        out = down;
        return;
    }
    ensureSize(out, down.width, down.height);
    kawaseUpAdd(std::as_const(scratch.up[level]).view(), offset, down.view(), out.view());
}

void bloomUpsampleStep(float offset, int width, int height, BloomScratch& scratch) {
    ensureSize(scratch.bloom, width, height);
    kawaseUp(std::as_const(scratch.up[0]).view(), offset, scratch.bloom.view());
}

// docs/algorithms.md §3.2 with §9.2's choices (see bloom.h): bright pass, 4 Downs, the additive Up
// chain, a last Up to the internal size, then HDR += intensity·bloom; the frame's own passes.
void bloom(const BloomParams& params, ImageView<const Rgba16f> hdrIn, BloomScratch& scratch,
           ImageView<Rgba16f> hdrOut) {
    checkSameSize("hdrIn vs hdrOut", hdrIn.width, hdrIn.height, hdrOut.width, hdrOut.height);
    checkNotEmpty("hdrIn", hdrIn.width, hdrIn.height);
    const float offset = bloomOffset(params.radius);
    bloomBrightStep(params.threshold, hdrIn, scratch);
    for (int k = 1; k <= kBloomLevels; ++k) bloomDownStep(k, offset, scratch);
    for (int k = kBloomLevels; k >= 1; --k) bloomUpStep(k, offset, scratch);
    bloomUpsampleStep(offset, hdrIn.width, hdrIn.height, scratch);
    bloomComposite(params.intensity, hdrIn, std::as_const(scratch.bloom).view(), hdrOut);
}

}  // namespace ohref::post
