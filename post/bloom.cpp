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
#include <memory>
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
void storeRow(const Float4* row, std::size_t n, Rgba16f* out) {
    storeHalfRow(reinterpret_cast<const float*>(row), &out[0].r.bits, 4 * n);
}

void storeRow(const std::vector<Float4>& row, Rgba16f* out) { storeRow(row.data(), row.size(), out); }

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

// A tap is the bilinear blend mix(mix(t00, t10, α), mix(t01, t11, α), β), mix(a, b, t) =
// a·(1 − t) + b·t: two horizontal mixes of source rows, then the vertical one (tapRow).
// The horizontal mixes, per source row: for x-offset o and source row r, h[x] = src(i0, r)·(1 − α)
// + src(i1, r)·α with destination column x's axis tap at o, the same for every tap that reads row
// r at that x-offset. One destination row's taps read a few neighbouring source rows, and each
// source row serves several destination rows (2–3 for Down, 4–5 for Up), so a task of rows
// computes each once, not once per tap and destination row. The task works in strips of
// kStripColumns destination columns, so what it holds stays in the L2 cache and below the
// allocator's fresh-page threshold: the source rows the strip reads, widened to float32 (exact),
// and the mixes, both direct-mapped by row, kSlots rows each. A row that is not held is computed
// again, so the values never depend on what was held, nor on the task's rows.
constexpr int kStripColumns = 128;

class HorizontalRows {
public:
    HorizontalRows(ImageView<const Rgba16f> src, const std::vector<AxisTaps>& columns)
        : src_(src), columns_(columns), mixes_(static_cast<std::size_t>(kOffsets) * kSlots * kStripColumns) {}

    // Starts the strip of destination columns [x0, x0 + n), n ≤ kStripColumns: forgets every row.
    void beginStrip(int x0, int n) {
        x0_ = x0;
        n_ = n;
        first_ = src_.width;
        int last = 0;
        for (int x = x0; x < x0 + n; ++x)
            for (const AxisTap& t : columns_[static_cast<std::size_t>(x)].at) {
                first_ = std::min({first_, t.i0, t.i1});
                last = std::max({last, t.i0, t.i1});
            }
        span_ = last - first_ + 1;
        if (source_.size() < static_cast<std::size_t>(kSlots) * span_) source_ = raster::PixelVector<Float4>(static_cast<std::size_t>(kSlots) * span_);
        std::fill(std::begin(sourceTags_), std::end(sourceTags_), -1);
        std::fill(std::begin(mixTags_), std::end(mixTags_), -1);
    }

    // The strip's mixes of source row r at x-offset o (index 0: column x0).
    const Float4* row(Offset o, int r) {
        const int slot = o * kSlots + r % kSlots;
        Float4* out = mixes_.data() + static_cast<std::size_t>(slot) * kStripColumns;
        if (mixTags_[slot] == r) return out;
        const Float4* in = source(r);
        for (int k = 0; k < n_; ++k) {
            const AxisTap& t = columns_[static_cast<std::size_t>(x0_ + k)].at[o];
            out[k] = (in[t.i0 - first_] * t.w0) + (in[t.i1 - first_] * t.w1);
        }
        mixTags_[slot] = r;
        return out;
    }

private:
    static constexpr int kSlots = 8;

    // Source row r's columns [first_, first_ + span_) as float32 (every half is a float32).
    const Float4* source(int r) {
        const int slot = r % kSlots;
        Float4* out = source_.data() + static_cast<std::size_t>(slot) * span_;
        if (sourceTags_[slot] != r) {
            static_assert(sizeof(Float4) == 4 * sizeof(float) && sizeof(Rgba16f) == 4 * sizeof(std::uint16_t));
            loadHalfRow(&src_.row(r)[static_cast<std::size_t>(first_)].r.bits, reinterpret_cast<float*>(out),
                        4 * static_cast<std::size_t>(span_));
            sourceTags_[slot] = r;
        }
        return out;
    }

    ImageView<const Rgba16f> src_;
    const std::vector<AxisTaps>& columns_;
    raster::PixelVector<Float4> mixes_, source_;
    int mixTags_[kOffsets * kSlots];
    int sourceTags_[kSlots];
    int x0_ = 0, n_ = 0, first_ = 0, span_ = 0;
};

// What a task of destination rows keeps: the horizontal rows and one strip of sums per tap group.
struct RowScratch {
    HorizontalRows horizontal;
    Float4 sum[kStripColumns], diagonal[kStripColumns];
    RowScratch(ImageView<const Rgba16f> src, const std::vector<AxisTaps>& columns) : horizontal(src, columns) {}
};

// Runs stripFn(y, x0, n, scratch) for every destination row y and strip [x0, x0 + n) of its
// columns, in ohref::parallelRows's fixed chunks of rows (each chunk one task, strip by strip).
template <class StripFn>
void forEachRowStrip(int height, int width, ImageView<const Rgba16f> src, const std::vector<AxisTaps>& columns,
                     const StripFn& stripFn) {
    ohref::parallelFor(
        tbb::blocked_range<int>(0, height, ohref::kRowsPerTask),
        [&](const tbb::blocked_range<int>& rows) {
            const auto scratch = std::make_unique<RowScratch>(src, columns);
            for (int x0 = 0; x0 < width; x0 += kStripColumns) {
                const int n = std::min(kStripColumns, width - x0);
                scratch->horizontal.beginStrip(x0, n);
                for (int y = rows.begin(); y != rows.end(); ++y) stripFn(y, x0, n, *scratch);
            }
        },
        tbb::simple_partitioner());
}

// Tap (ox, oy) of every pixel of a strip: (top·(1 − β)) + (bottom·β) of the horizontal mixes of
// its two source rows; combine(k, value) folds it into the strip's pixel k's sum.
template <class Combine>
void tapRow(HorizontalRows& horizontal, Offset ox, const AxisTap& ty, int n, const Combine& combine) {
    const Float4* top = horizontal.row(ox, ty.i0);
    const Float4* bottom = horizontal.row(ox, ty.i1);  // i1 is i0 or the next row: another slot
    for (int k = 0; k < n; ++k) combine(k, (top[k] * ty.w0) + (bottom[k] * ty.w1));
}

// docs/algorithms.md §3.1 Up, before the store: the axis taps at ±2h (weight 1), then the diagonal
// taps at (±h.x, ±h.y) (weight 2), summed in the order §3.1 writes them, divided by 12, for a strip
// of a destination row into scratch.sum (each pixel's sums in that order: the taps are the outer
// loop). (KWin's shader interleaves axis and diagonal taps around the circle; the engine's shader
// is not in the spec, so §3.1's grouping is the reference. The orders differ by float32 round-off only.)
void kawaseUpStrip(RowScratch& scratch, const AxisTaps& ty, int n) {
    Float4* axis = scratch.sum;
    Float4* diagonal = scratch.diagonal;
    const auto set = [](Float4* v) { return [v](int k, Float4 t) { v[k] = t; }; };
    const auto add = [](Float4* v) { return [v](int k, Float4 t) { v[k] += t; }; };
    tapRow(scratch.horizontal, kMinus2, ty.at[kCentre], n, set(axis));
    tapRow(scratch.horizontal, kPlus2, ty.at[kCentre], n, add(axis));
    tapRow(scratch.horizontal, kCentre, ty.at[kPlus2], n, add(axis));
    tapRow(scratch.horizontal, kCentre, ty.at[kMinus2], n, add(axis));
    tapRow(scratch.horizontal, kMinus1, ty.at[kPlus1], n, set(diagonal));
    tapRow(scratch.horizontal, kPlus1, ty.at[kPlus1], n, add(diagonal));
    tapRow(scratch.horizontal, kPlus1, ty.at[kMinus1], n, add(diagonal));
    tapRow(scratch.horizontal, kMinus1, ty.at[kMinus1], n, add(diagonal));
    for (int k = 0; k < n; ++k) axis[k] = (axis[k] + (2.0f * diagonal[k])) / 12.0f;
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
    const std::vector<AxisTaps> columns = columnTaps(dst.width, h.x, src.width);
    forEachRowStrip(dst.height, dst.width, src, columns, [&](int y, int x0, int n, RowScratch& scratch) {
        const AxisTaps ty = axisTaps(texelCentre(y, dst.height), h.y, src.height);
        // Each pixel's sum in the shader's tap order: centre·4, then the four diagonals
        Float4* sum = scratch.sum;
        const auto add = [sum](int k, Float4 t) { sum[k] += t; };
        tapRow(scratch.horizontal, kCentre, ty.at[kCentre], n, [sum](int k, Float4 t) { sum[k] = t * 4.0f; });
        tapRow(scratch.horizontal, kMinus1, ty.at[kMinus1], n, add);
        tapRow(scratch.horizontal, kPlus1, ty.at[kPlus1], n, add);
        tapRow(scratch.horizontal, kPlus1, ty.at[kMinus1], n, add);
        tapRow(scratch.horizontal, kMinus1, ty.at[kPlus1], n, add);
        for (int k = 0; k < n; ++k) sum[k] = sum[k] / 8.0f;
        storeRow(sum, static_cast<std::size_t>(n), dst.row(y).data() + x0);
    });
}

// docs/algorithms.md §3.1 Up (Bjørge 2015), stored once.
void kawaseUp(ImageView<const Rgba16f> src, float offset, ImageView<Rgba16f> dst) {
    checkNotEmpty("up source", src.width, src.height);
    const glm::vec2 h = halfpixel(src, offset);
    const std::vector<AxisTaps> columns = columnTaps(dst.width, h.x, src.width);
    forEachRowStrip(dst.height, dst.width, src, columns, [&](int y, int x0, int n, RowScratch& scratch) {
        kawaseUpStrip(scratch, axisTaps(texelCentre(y, dst.height), h.y, src.height), n);
        storeRow(scratch.sum, static_cast<std::size_t>(n), dst.row(y).data() + x0);
    });
}

// docs/algorithms.md §3.2 step 3 and §9.2, the additive chain: U_k = Up(U_{k+1}) + L_k. The sum is
// formed in float32 and rounded to fp16 once, as a shader that reads L_k and returns the sum does.
void kawaseUpAdd(ImageView<const Rgba16f> src, float offset, ImageView<const Rgba16f> add,
                 ImageView<Rgba16f> dst) {
    checkNotEmpty("up source", src.width, src.height);
    checkSameSize("up addend", add.width, add.height, dst.width, dst.height);
    const glm::vec2 h = halfpixel(src, offset);
    const std::vector<AxisTaps> columns = columnTaps(dst.width, h.x, src.width);
    forEachRowStrip(dst.height, dst.width, src, columns, [&](int y, int x0, int n, RowScratch& scratch) {
        kawaseUpStrip(scratch, axisTaps(texelCentre(y, dst.height), h.y, src.height), n);
        const Rgba16f* level = add.row(y).data() + x0;
        for (int k = 0; k < n; ++k) scratch.sum[k] = scratch.sum[k] + load4(level[k]);
        storeRow(scratch.sum, static_cast<std::size_t>(n), dst.row(y).data() + x0);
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
