// ref/frame/pass_table_test.cpp: the table of passes and buffers (ref/frame/pass_table.h) is well
// formed, and the frame it describes is the pipeline's: the pass lists of every preset,
// supersampling and DoF combination, with their inputs and outputs, spelled out here.
#include "ref/frame/frame.h"
#include "ref/frame/pass_table.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <vector>

namespace ohref::ref {
namespace {

using Names = std::vector<std::string>;

Job jobOf(Quality q, int supersample, bool dof) {
    Job job;
    job.width = 96;
    job.height = 54;
    job.quality = q;
    job.supersample = supersample;
    job.dof.enabled = dof;
    return job;
}

// Every (preset, supersample, DoF) combination.
std::vector<Job> everyCombination() {
    std::vector<Job> jobs;
    for (Quality q : {Quality::High, Quality::Medium, Quality::Low})
        for (int k : {1, 2, 3})
            for (bool dof : {false, true}) jobs.push_back(jobOf(q, k, dof));
    return jobs;
}

std::string describe(const Job& job) {
    return "quality " + std::to_string(qualityIndex(job.quality)) + ", supersample " + std::to_string(job.supersample) +
           (job.dof.enabled ? ", dof" : "");
}

Names passNames(const Job& job) {
    Names names;
    for (const PassDesc& p : framePasses(job)) names.push_back(p.name);
    return names;
}

bool snakeCase(std::string_view s) {
    return !s.empty() && s[0] >= 'a' && s[0] <= 'z' &&
           std::all_of(s.begin(), s.end(), [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'; });
}

// The pipeline as written out: the passes of a job and what each reads and writes, "hdr" being the
// HDR buffer the last pass before wrote (the engine's ping-pong), likewise the view depth and the LDR.
std::vector<PassDesc> expectedPasses(const Job& job) {
    const bool high = job.quality == Quality::High, low = job.quality == Quality::Low, supersampled = job.supersample > 1;
    std::vector<PassDesc> p;
    const auto add = [&](std::string name, std::string group, Names in, Names out) { p.push_back({name, group, in, out}); };
    add("skinning", "cpu", {}, {"posed_vertices"});
    add("shadow", "shadow", {"posed_vertices"}, {"shadow_depth"});
    add("raster", "raster", {"posed_vertices"}, {"depth", "triangle_id"});
    add("forward", "forward", {"posed_vertices", "triangle_id", "shadow_depth"}, {"hdr_color", "sss_accum", "skin_mask", "view_depth"});
    std::string hdr = "hdr_color", viewDepth = "view_depth", ldr = "ldr_tonemap";
    if (!low) {
        add("sss_blur_h", "sss", {"sss_accum", "skin_mask", "view_depth"}, {"sss_horizontal"});
        add("sss_blur_v", "sss", {"sss_horizontal", "skin_mask", "view_depth"}, {"sss_blurred"});
        add("sss_composite", "sss", {hdr, "sss_accum", "sss_blurred", "skin_mask"}, {"hdr_sss"});
        hdr = "hdr_sss";
    }
    if (supersampled) {
        add("resolve", "resolve", {hdr, "view_depth"}, {"hdr_resolved", "view_depth_resolved"});
        hdr = "hdr_resolved", viewDepth = "view_depth_resolved";
    }
    if (!low) {
        add("bloom_bright", "bloom", {hdr}, {"bloom_bright"});
        add("bloom_down_1", "bloom", {"bloom_bright"}, {"bloom_down_1"});
        add("bloom_down_2", "bloom", {"bloom_down_1"}, {"bloom_down_2"});
        add("bloom_down_3", "bloom", {"bloom_down_2"}, {"bloom_down_3"});
        add("bloom_down_4", "bloom", {"bloom_down_3"}, {"bloom_down_4"});
        add("bloom_up_4", "bloom", {"bloom_down_4"}, {"bloom_up_4"});
        add("bloom_up_3", "bloom", {"bloom_up_4", "bloom_down_3"}, {"bloom_up_3"});
        add("bloom_up_2", "bloom", {"bloom_up_3", "bloom_down_2"}, {"bloom_up_2"});
        add("bloom_up_1", "bloom", {"bloom_up_2", "bloom_down_1"}, {"bloom_up_1"});
        add("bloom_upsample", "bloom", {"bloom_up_1"}, {"bloom"});
        add("bloom_composite", "bloom", {hdr, "bloom"}, {"hdr_bloom"});
        hdr = "hdr_bloom";
    }
    if (high && job.dof.enabled) {
        add("dof_mask", "dof", {"posed_vertices", "triangle_id"}, {"background_mask"});
        add("dof", "dof", {hdr, viewDepth, "background_mask"}, {"hdr_dof"});
        hdr = "hdr_dof";
    }
    add("tonemap", "tonemap", {hdr}, {"ldr_tonemap"});
    if (!low && !supersampled) {
        add("fxaa", "fxaa", {ldr}, {"ldr_fxaa"});
        ldr = "ldr_fxaa";
    }
    add("blit", "blit", {ldr}, {"final"});
    return p;
}

TEST(PassTable, RowsAreInIdOrderWithUniqueSnakeCaseNames) {
    std::set<std::string_view> names;
    for (int i = 0; i < kBufferCount; ++i) {
        const BufferRow& b = bufferTable()[i];
        EXPECT_EQ(toIndex(b.id), i);
        EXPECT_TRUE(snakeCase(b.name)) << b.name;
        EXPECT_TRUE(names.insert(b.name).second) << b.name << " twice";
        EXPECT_EQ(findBufferId(b.name), b.id);
        EXPECT_EQ(bufferName(b.id), b.name);
    }
    std::set<std::string_view> passes;
    for (int i = 0; i < kPassCount; ++i) {
        const PassRow& p = passTable()[i];
        EXPECT_EQ(toIndex(p.id), i);
        EXPECT_TRUE(snakeCase(p.name)) << p.name;
        EXPECT_TRUE(passes.insert(p.name).second) << p.name << " twice";
        EXPECT_EQ(findPassId(p.name), p.id);
        EXPECT_NE(p.run, nullptr) << p.name;
    }
    EXPECT_FALSE(findBufferId("hdr"));
    EXPECT_FALSE(findPassId("bloom"));  // a group, not a pass
    EXPECT_EQ(findGroupId("bloom"), GroupId::Bloom);
}

TEST(PassTable, GroupsAreKPassesInPipelineOrderAndContiguous) {
    Names groups;
    for (const PassInfo& g : kPasses) groups.push_back(std::string(g.name));
    EXPECT_EQ(groups, (Names{"cpu", "shadow", "textures", "raster", "forward", "sss", "resolve", "bloom", "dof", "tonemap", "fxaa", "blit"}));
    // ohref pass GROUP runs a contiguous range: each group's passes follow one another, in group order.
    for (int i = 1; i < kPassCount; ++i) EXPECT_LE(toIndex(passTable()[i - 1].group), toIndex(passTable()[i].group)) << passTable()[i].name;
    for (const PassInfo& g : kPasses) EXPECT_GT(g.costMsPerMpx, 0.0) << g.name;
}

TEST(PassTable, EveryBufferHasExactlyOneWriter) {
    for (const BufferRow& b : bufferTable()) {
        int writers = 0;
        for (const PassRow& p : passTable()) writers += static_cast<int>(std::count(p.outputs.begin(), p.outputs.end(), b.id));
        EXPECT_EQ(writers, 1) << b.name;
        const PassRow& writer = passRow(bufferWriter(b.id));
        EXPECT_NE(std::find(writer.outputs.begin(), writer.outputs.end(), b.id), writer.outputs.end()) << b.name;
    }
    EXPECT_EQ(bufferWriter(BufferId::PosedVertices), PassId::Skinning);
    EXPECT_EQ(bufferWriter(BufferId::BackgroundMask), PassId::DofMask);
    EXPECT_EQ(bufferWriter(BufferId::Bloom), PassId::BloomUpsample);
}

TEST(PassTable, ReadersIncludeTheLatestOfAChain) {
    const auto names = [](BufferId id) {
        Names out;
        for (PassId p : bufferReaders(id)) out.push_back(std::string(passName(p)));
        return out;
    };
    EXPECT_EQ(names(BufferId::HdrColor), (Names{"sss_composite", "resolve", "bloom_bright", "bloom_composite", "dof", "tonemap"}));
    EXPECT_EQ(names(BufferId::ViewDepth), (Names{"sss_blur_h", "sss_blur_v", "resolve", "dof"}));
    EXPECT_EQ(names(BufferId::LdrTonemap), (Names{"fxaa", "blit"}));
    EXPECT_EQ(names(BufferId::BloomDown2), (Names{"bloom_down_3", "bloom_up_2"}));
    EXPECT_TRUE(names(BufferId::Final).empty());
    EXPECT_TRUE(names(BufferId::Depth).empty());  // written for the golden set and backends; no pass reads it
}

// For every combination, each pass reads only what a pass before it in the list wrote.
TEST(PassTable, EveryInputIsWrittenByAnEarlierPass) {
    for (const Job& job : everyCombination()) {
        std::set<BufferId> written;
        for (const FramePass& p : framePassList(job)) {
            for (BufferId in : p.inputs)
                EXPECT_TRUE(written.count(in)) << describe(job) << ": " << passName(p.pass) << " reads " << bufferName(in)
                                               << " before any pass wrote it";
            for (BufferId out : p.outputs) EXPECT_TRUE(written.insert(out).second) << describe(job) << ": " << bufferName(out);
        }
    }
}

// The table gives the pipeline's pass list, with the latest-HDR ping-pong, for every combination.
TEST(PassTable, FramePassesAreThePipelinesForEveryPresetSupersampleAndDof) {
    for (const Job& job : everyCombination()) {
        const std::vector<PassDesc> expected = expectedPasses(job), actual = framePasses(job);
        ASSERT_EQ(actual.size(), expected.size()) << describe(job);
        for (std::size_t i = 0; i < actual.size(); ++i) {
            EXPECT_EQ(actual[i].name, expected[i].name) << describe(job);
            EXPECT_EQ(actual[i].group, expected[i].group) << describe(job) << ": " << actual[i].name;
            EXPECT_EQ(actual[i].inputs, expected[i].inputs) << describe(job) << ": " << actual[i].name;
            EXPECT_EQ(actual[i].outputs, expected[i].outputs) << describe(job) << ": " << actual[i].name;
        }
    }
}

TEST(PassTable, PassListsOfThePresets) {
    const Names shading = {"skinning", "shadow", "raster", "forward"};
    const Names sss = {"sss_blur_h", "sss_blur_v", "sss_composite"};
    const Names bloom = {"bloom_bright", "bloom_down_1", "bloom_down_2", "bloom_down_3", "bloom_down_4", "bloom_up_4",
                         "bloom_up_3",   "bloom_up_2",   "bloom_up_1",   "bloom_upsample", "bloom_composite"};
    const auto join = [](std::initializer_list<Names> parts) {
        Names out;
        for (const Names& p : parts) out.insert(out.end(), p.begin(), p.end());
        return out;
    };
    EXPECT_EQ(passNames(jobOf(Quality::High, 1, false)), join({shading, sss, bloom, {"tonemap", "fxaa", "blit"}}));
    EXPECT_EQ(passNames(jobOf(Quality::High, 1, true)), join({shading, sss, bloom, {"dof_mask", "dof", "tonemap", "fxaa", "blit"}}));
    EXPECT_EQ(passNames(jobOf(Quality::Medium, 1, true)), join({shading, sss, bloom, {"tonemap", "fxaa", "blit"}}));
    EXPECT_EQ(passNames(jobOf(Quality::Low, 1, true)), join({shading, {"tonemap", "blit"}}));
    EXPECT_EQ(passNames(jobOf(Quality::High, 2, true)), join({shading, sss, {"resolve"}, bloom, {"dof_mask", "dof", "tonemap", "blit"}}));
    EXPECT_EQ(passNames(jobOf(Quality::Low, 3, false)), join({shading, {"resolve", "tonemap", "blit"}}));
    // The chains: supersampled with DoF, the post stack reads the resolved buffers.
    const std::vector<PassDesc> passes = framePasses(jobOf(Quality::High, 2, true));
    EXPECT_EQ(passes[findPass(passes, "bloom_bright")].inputs, (Names{"hdr_resolved"}));
    EXPECT_EQ(passes[findPass(passes, "dof")].inputs, (Names{"hdr_bloom", "view_depth_resolved", "background_mask"}));
    EXPECT_EQ(passes[findPass(passes, "tonemap")].inputs, (Names{"hdr_dof"}));
    EXPECT_EQ(passes[findPass(passes, "blit")].inputs, (Names{"ldr_tonemap"}));
}

TEST(PassTable, RunConditions) {
    EXPECT_TRUE(passRuns(PassId::Fxaa, jobOf(Quality::Medium, 1, false)));
    EXPECT_FALSE(passRuns(PassId::Fxaa, jobOf(Quality::Medium, 2, false)));
    EXPECT_FALSE(passRuns(PassId::Fxaa, jobOf(Quality::Low, 1, false)));
    EXPECT_TRUE(passRuns(PassId::Resolve, jobOf(Quality::Low, 2, false)));
    EXPECT_FALSE(passRuns(PassId::Resolve, jobOf(Quality::High, 1, false)));
    EXPECT_TRUE(groupRuns(GroupId::Dof, jobOf(Quality::High, 1, true)));
    EXPECT_FALSE(groupRuns(GroupId::Dof, jobOf(Quality::Medium, 1, true)));
    EXPECT_FALSE(groupRuns(GroupId::Sss, jobOf(Quality::Low, 1, true)));
    EXPECT_FALSE(groupRuns(GroupId::Textures, jobOf(Quality::High, 1, true)));  // no pass of its own
}

struct ExpectedBuffer {
    std::string name, part;
    int width, height;
};

TEST(PassTable, BufferDescsSizesAndParts) {
    // 96×54 at high: the internal size is the canvas; bloom levels 48×27, 24×13, 12×6, 6×3.
    const std::vector<ExpectedBuffer> high = {
        {"posed_vertices", "", 0, 0},        {"shadow_depth", "shadow", 2048, 2048}, {"depth", "frame", 96, 54},
        {"triangle_id", "frame", 96, 54},    {"hdr_color", "frame", 96, 54},         {"sss_accum", "frame", 96, 54},
        {"skin_mask", "frame", 96, 54},      {"view_depth", "frame", 96, 54},        {"sss_horizontal", "frame", 96, 54},
        {"sss_blurred", "frame", 96, 54},    {"hdr_sss", "frame", 96, 54},           {"hdr_resolved", "frame", 96, 54},
        {"view_depth_resolved", "frame", 96, 54}, {"bloom_bright", "frame", 96, 54}, {"bloom_down_1", "bloom_1", 48, 27},
        {"bloom_down_2", "bloom_2", 24, 13}, {"bloom_down_3", "bloom_3", 12, 6},     {"bloom_down_4", "bloom_4", 6, 3},
        {"bloom_up_4", "bloom_4", 6, 3},     {"bloom_up_3", "bloom_3", 12, 6},       {"bloom_up_2", "bloom_2", 24, 13},
        {"bloom_up_1", "bloom_1", 48, 27},   {"bloom", "frame", 96, 54},             {"hdr_bloom", "frame", 96, 54},
        {"background_mask", "frame", 96, 54}, {"hdr_dof", "frame", 96, 54},          {"ldr_tonemap", "frame", 96, 54},
        {"ldr_fxaa", "frame", 96, 54},       {"final", "frame", 96, 54},
    };
    const std::vector<BufferDesc> descs = frameBufferDescs(jobOf(Quality::High, 1, false));
    ASSERT_EQ(descs.size(), high.size());
    for (std::size_t i = 0; i < descs.size(); ++i) {
        EXPECT_EQ(descs[i].name, high[i].name);
        EXPECT_EQ(descs[i].part, high[i].part) << high[i].name;
        EXPECT_EQ(descs[i].width, high[i].width) << high[i].name;
        EXPECT_EQ(descs[i].height, high[i].height) << high[i].name;
    }
    EXPECT_EQ(descs[0].format, BufferFormat::Vertices);
    EXPECT_EQ(descs[2].format, BufferFormat::Depth24);
    EXPECT_EQ(findBuffer(descs, "triangle_id")->format, BufferFormat::R32ui);
    EXPECT_EQ(findBuffer(descs, "sss_blurred")->format, BufferFormat::Rgb16f);
    EXPECT_EQ(findBuffer(descs, "background_mask")->format, BufferFormat::Mask8);
    EXPECT_EQ(findBuffer(descs, "ldr_fxaa")->format, BufferFormat::Rgba8);

    // Supersampled ×2: the shading buffers in part "supersampled" at 192×108.
    const std::vector<BufferDesc> ss = frameBufferDescs(jobOf(Quality::Medium, 2, false));
    EXPECT_EQ(findBuffer(ss, "hdr_sss")->part, "supersampled");
    EXPECT_EQ(findBuffer(ss, "hdr_sss")->width, 192);
    EXPECT_EQ(findBuffer(ss, "hdr_resolved")->part, "frame");
    EXPECT_EQ(findBuffer(ss, "hdr_resolved")->width, 96);
    EXPECT_EQ(findBuffer(ss, "shadow_depth")->width, 1024);
    // Low: the internal size is half the canvas, which gets a part of its own.
    const std::vector<BufferDesc> low = frameBufferDescs(jobOf(Quality::Low, 1, false));
    EXPECT_EQ(findBuffer(low, "hdr_color")->width, 48);
    EXPECT_EQ(findBuffer(low, "final")->width, 96);
    EXPECT_EQ(findBuffer(low, "final")->part, "canvas");
    EXPECT_EQ(findBuffer(low, "shadow_depth")->width, 512);
}

// Every buffer but posed_vertices (its own file) is an EXR layer, once.
TEST(PassTable, ExrLayerOrderHasEveryImageBufferOnce) {
    std::set<BufferId> seen;
    for (BufferId id : exrLayerOrder()) {
        EXPECT_NE(id, BufferId::PosedVertices);
        EXPECT_TRUE(seen.insert(id).second) << bufferName(id);
    }
    EXPECT_EQ(seen.size(), static_cast<std::size_t>(kBufferCount - 1));
    EXPECT_EQ(bufferName(exrLayerOrder().front()), "hdr_color");
    EXPECT_EQ(bufferName(exrLayerOrder().back()), "bloom");
    EXPECT_EQ(bufferPart(BufferId::PosedVertices, false, true), "");
    EXPECT_EQ(bufferPart(BufferId::Depth, true, true), "supersampled");
    EXPECT_EQ(bufferPart(BufferId::Final, true, false), "canvas");
    EXPECT_EQ(bufferPart(BufferId::BloomUp3, false, true), "bloom_3");
}

}  // namespace
}  // namespace ohref::ref
