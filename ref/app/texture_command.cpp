// ref/app/texture_command.cpp: `ohref texture FILE [--level N] [--linear] [-o out.exr]`
// (docs/cli.md): what the reference samples from one texture file.
//
// Decodes a PNG, JPEG or KTX2 as a glTF image is decoded (ref/scene/texture_file.h) and writes
// the levels the sampler reads, in linear float RGBA: a KTX2's own levels as decoded (its format
// decides the decode), a PNG's or JPEG's chain as the frame builds it (sRGB, as a base colour or
// emissive slot reads it; --linear for data slots). Every level is one part of a multi-part EXR
// ("level_0", "level_1", ..., each with the layer "texture"); --level N, or a texture of one
// level, gives a plain single-part EXR. The decode it used is printed. Written atomically: a bad input
// or level is exit 2 and no file.
#include "ref/app/commands.h"
#include "ref/app/options.h"
#include "ref/io/error.h"
#include "ref/io/output.h"
#include "ref/scene/texture_file.h"
#include "shading/texture.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>
#include <vector>

namespace ohref::ref {
namespace {

int commandTexture(const std::string& file, int level, bool linear, const std::string& out) {
    checkOutputs({{"-o", out}}, {{"FILE", file}});
    const Texture t = readTextureFile(file);
    const bool ktx2 = t.levels != nullptr;
    if (ktx2 && linear)
        throw InputError(file + ": --linear: applies to PNG and JPEG; a KTX2's format decides its decode (" +
                         t.format + ")");
    const shading::Texture2D built = ktx2 ? shading::Texture2D{} : shading::makeTexture(t.image, !linear);
    const shading::Texture2D& tex = ktx2 ? *t.levels : built;
    const int levels = static_cast<int>(tex.levels.size());
    if (level >= levels)
        throw InputError(file + ": --level " + std::to_string(level) + ": the texture has " + std::to_string(levels) +
                         " level" + (levels == 1 ? "" : "s") + " (0.." + std::to_string(levels - 1) + ")");
    const bool bc7 = t.format.find("BC7") != std::string::npos;
    const std::string decode =
        ktx2 ? (t.format + ": the file's own levels, " +
                (t.format == "KTX2 BC7_SRGB" ? "sRGB decoded per texel (exact table), alpha byte/255"
                 : bc7                      ? "linear, byte/255"
                                            : "BC5 as float per the specification, blue 0, alpha 1"))
             : (t.format + ": " + (linear ? "linear, byte/255" : "sRGB decoded per texel (exact table), alpha byte/255") +
                ", mips built by the 2x2 box filter in linear space");
    std::string sizes;
    for (int l = 0; l < levels; ++l)
        sizes += (l ? " " : "") + std::to_string(tex.levels[l].width) + "x" + std::to_string(tex.levels[l].height);
    const StringMetadata metadata{{"ohref:version", OHREF_VERSION}, {"ohref:texture", file}, {"ohref:decode", decode}};
    std::vector<ExrPart> parts;
    for (int l = (level >= 0 ? level : 0); l < (level >= 0 ? level + 1 : levels); ++l)
        parts.push_back({"level_" + std::to_string(l), {ExrLayer{"texture", &tex.levels[l]}}});
    writeExrParts(out, parts, metadata);
    std::printf("ohref: %s: %s\n", file.c_str(), decode.c_str());
    std::printf("ohref: %d level%s: %s\n", levels, levels == 1 ? "" : "s", sizes.c_str());
    const std::string what = level >= 0 ? "level " + std::to_string(level)
                             : levels == 1 ? std::string("level 0")
                                           : std::to_string(levels) + " parts, level_0..level_" + std::to_string(levels - 1);
    std::printf("ohref: wrote %s (%s)\n", out.c_str(), what.c_str());
    return 0;
}

class TextureCommand final : public Command {
  public:
    CLI::App* addTo(CLI::App& app) override {
        CLI::App* cmd = app.add_subcommand("texture", "Write what the reference samples from a texture file (PNG, JPEG, KTX2)");
        cmd->add_option("file", file_, "PNG, JPEG or KTX2 (BC7, BC5) texture")->required();
        cmd->add_option("--level", level_, "Write this level alone (default: every level, one EXR part each)")
            ->check(CLI::NonNegativeNumber);
        cmd->add_flag("--linear", linear_, "PNG/JPEG: decode as linear data (ORM, normal) instead of sRGB colour");
        cmd->add_option("-o,--output", out_, "Output EXR");
        return cmd;
    }
    int run() override { return commandTexture(file_, level_, linear_, out_); }

  private:
    std::string file_, out_ = "texture.exr";
    int level_ = -1;
    bool linear_ = false;
};

}  // namespace

std::unique_ptr<Command> textureCommand() { return std::make_unique<TextureCommand>(); }

}  // namespace ohref::ref
