// ref/app/info_command.cpp: the commands that read a scene without rendering it (docs/cli.md):
// `ohref info` (a summary and the CPU phase), `ohref pose` (the job's PoseFrame as JSON) and
// `ohref export-scene` (the scene as .glb, its environment as .exr and job.json, for a GPU
// backend).
#include "ref/app/commands.h"
#include "ref/app/options.h"
#include "ref/io/atomic_file.h"
#include "ref/io/error.h"
#include "ref/io/input_file.h"
#include "ref/io/stopwatch.h"
#include "ref/pose/cpu_phase.h"
#include "ref/pose/pose_file.h"
#include "ref/pose/pose_stream.h"
#include "ref/scene/environment.h"
#include "ref/scene/gltf_export.h"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <memory>
#include <filesystem>
#include <string>

namespace ohref::ref {
namespace {

// `ohref pose --poses FILE --frame N`: what `render --frames --poses` gives frame N.
struct PoseStreamOptions {
    std::string poses;
    int frame = -1;
    double fps = 24.0;
    int frameStep = 1;
    bool holdLast = false;
    std::string character;  // --character NAME|INDEX: whose pose to write (required for several)
};

int commandPose(const std::string& jobArg, const std::string& out, const PoseStreamOptions& ps) {
    Job job = jobFromArgument(jobArg, false);
    if (ps.poses.empty() && ps.frame >= 0) throw InputError("--frame: needs --poses");
    if (ps.poses.empty() && ps.holdLast) throw InputError("--poses-hold-last: needs --poses");
    if (!ps.poses.empty()) {
        if (ps.frame < 0) throw InputError("--poses " + ps.poses + ": needs --frame N (the frame whose pose to write)");
        if (!(ps.fps > 0.0) || !std::isfinite(ps.fps)) throw InputError("--fps: must be a positive number of frames per second");
        checkInputFile(ps.poses, kMaxInputFileBytes, "a pose stream");
    }
    checkOutputs({{"-o", out}});
    if (ps.character.empty() && job.characters.size() > 1)
        throw InputError("ohref pose: " + job.path + " has " + std::to_string(job.characters.size()) +
                         " characters: --character NAME|INDEX picks whose pose to write (" + characterKeys(job) + ")");
    const std::size_t k = ps.character.empty() ? 0 : characterIndex(job, ps.character, "--character");
    const JobScenes loaded = loadJobScene(job, false);
    if (!ps.poses.empty()) {
        // The very selection of `render --frames --poses` (ref/pose/pose_stream.h): the stream
        // is read for every character, as the render reads it.
        const auto stream = std::make_shared<const PoseStream>(loadPoseStream(ps.poses, streamCharacters(job, loaded.characters)));
        std::vector<std::string> warnings = stream->checkOrder(ps.holdLast);
        const PoseSelection s = stream->selectFrame(ps.frame, ps.frameStep, ps.fps, ps.holdLast);
        if (s.held) warnings.push_back(s.warning);
        for (const std::string& w : warnings) std::fprintf(stderr, "ohref: warning: %s\n", w.c_str());
        giveStreamPoses(job, stream, s.entry);
    }
    // The character's own pose, before its transform places it (as a pose file gives it).
    const PoseFrame pose = characterPose(loaded.characters[k], job, k);
    writeFileAtomic(out, poseToJson(pose, loaded.characters[k]));
    std::printf("ohref: wrote %s (%zu joints, t = %g s)\n", out.c_str(), pose.joints.size(), pose.timestamp);
    return 0;
}

// The file stem of a character's scene in the export ("human" for builtin:human).
std::string sceneStem(const std::string& scene) {
    return scene == "builtin:human" ? std::string("human") : std::filesystem::path(scene).stem().string();
}

int commandExportScene(const std::string& sceneArg, const std::string& jobArg, const std::string& dir, bool ktx2) {
    Job job = jobFromArgument(jobArg, false);
    if (!sceneArg.empty()) {
        if (!job.characters.empty())
            throw InputError("--scene: " + job.path + " gives its characters in /characters; --scene replaces the scene of a one-character job");
        job.scene = sceneArg;
    }
    probeOutputFolder(dir);
    const JobScenes loaded = loadJobScene(job, false);
    const EnvironmentImage env = loadJobEnvironment(job);

    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw InputError(dir + ": cannot create the output folder: " + ec.message());
    const std::string envStem = job.environment == "builtin:studio"
                                    ? std::string("studio")
                                    : std::filesystem::path(job.environment).stem().string();
    const std::filesystem::path folder(dir);
    // A job that renders KTX2 textures exports them as such, so the GLB holds the very blocks.
    // One GLB per character (at the level of detail the job draws, docs/scene.md "LOD groups"):
    // <stem>.glb for a one-character job, character<i>_<stem>.glb for each of several.
    // The exported job names the exported files, relative to itself; a pose file is inlined as
    // the pose it gives (pose.json, or pose<i>.json per character), so the folder is self-contained.
    Job exported = job;
    exported.environment = envStem + ".exr";
    const bool several = !job.characters.empty();
    std::string written;
    for (std::size_t i = 0; i < loaded.characters.size(); ++i) {
        const Job one = characterJob(job, i);
        const std::string index = several ? std::to_string(i) : std::string();
        const std::string glb = (several ? "character" + index + "_" : std::string()) + sceneStem(one.scene) + ".glb";
        exportGlb(loaded.characters[i], (folder / glb).string(), GlbExportOptions{ktx2 || job.textures == TextureEncoding::Ktx2});
        PoseDesc& pose = several ? exported.characters[i].pose : exported.pose;
        (several ? exported.characters[i].scene : exported.scene) = glb;
        // The exported GLB holds the drawn level only.
        (several ? exported.characters[i].lod : exported.lod) = 0;
        if (!one.pose.file.empty()) {
            const std::string poseFile = "pose" + index + ".json";
            writeFileAtomic((folder / poseFile).string(), poseToJson(poseForJob(loaded.characters[i], one), loaded.characters[i]));
            pose.file = poseFile;
            pose.morphWeights.clear();
        }
        written += glb + ", ";
    }
    writeEnvironmentExr(env, (folder / (envStem + ".exr")).string());
    writeFileAtomic((folder / "job.json").string(), jobToJson(exported));
    std::printf("ohref: wrote %s/{%s%s.exr, job.json}\n", dir.c_str(), written.c_str(), envStem.c_str());
    return 0;
}

// One scene's counts, as `ohref info` prints them.
void printScene(const Scene& scene, double loadMs) {
    std::size_t prims = 0, tris = 0, verts = 0, targets = 0, facsMapped = 0;
    for (const Mesh& m : scene.meshes) {
        for (const Primitive& p : m.primitives) {
            ++prims;
            tris += p.indices.size() / 3;
            verts += p.positions.size();
        }
        if (!m.primitives.empty()) targets += m.primitives[0].targets.size();
        for (int f : m.targetFacs) facsMapped += f >= 0 ? 1 : 0;
    }
    std::size_t joints = 0, sss = 0;
    for (const Skin& s : scene.skins) joints += s.joints.size();
    for (const Material& m : scene.materials) sss += m.sss ? 1 : 0;
    std::printf("scene        %s (loaded in %.1f ms)\n", scene.source.c_str(), loadMs);
    std::printf("nodes        %zu\nmeshes       %zu (%zu primitives, %zu triangles, %zu vertices)\n", scene.nodes.size(),
                scene.meshes.size(), prims, tris, verts);
    std::printf("morphs       %zu targets, %zu carry FACS weights, %zu weights of their own\n", targets, facsMapped,
                targets - facsMapped);
    std::size_t undecodable = 0;
    for (const Texture& t : scene.textures) undecodable += t.undecodable.empty() ? 0 : 1;
    std::printf("skins        %zu (%zu joints)\nmaterials    %zu (%zu skin)\ntextures     %zu", scene.skins.size(), joints,
                scene.materials.size(), sss, scene.textures.size());
    if (undecodable > 0) std::printf(" (%zu not decodable by ohref: shading them is refused)", undecodable);
    std::printf("\n");
    for (const Animation& a : scene.animations)
        std::printf("animation    \"%s\" %.3f s, %zu channels\n", a.name.c_str(), a.duration(), a.channels.size());
}

int commandInfo(const std::string& arg) {
    const Job job = jobFromArgument(arg, true);
    Stopwatch watch;
    const JobScenes loaded = loadJobScene(job, false);
    const double loadMs = watch.ms();
    for (std::size_t c = 0; c < loaded.characters.size(); ++c) {
        if (loaded.characters.size() > 1) std::printf("character    %zu\n", c);
        printScene(loaded.characters[c], loadMs);
    }

    watch.restart();
    const CpuPhase cpu = runCpuPhase(loaded.characters, job);
    const double cpuMs = watch.ms();
    std::printf("cpu phase    %.1f ms (pose, skinning, culling) at t = %g s\n", cpuMs, cpu.pose.timestamp);
    for (const PosedMesh& m : cpu.posed.meshes) {
        const Aabb& b = m.worldBounds;
        const Scene& scene = loaded.characters[static_cast<std::size_t>(m.character)];
        const std::string who = loaded.characters.size() > 1 ? "character " + std::to_string(m.character) + " " : std::string();
        std::printf("  %snode %-3d %-24s %s%s [%.3f %.3f %.3f] .. [%.3f %.3f %.3f]\n", who.c_str(), m.node,
                    ("\"" + scene.nodes[m.node].name + "\"").c_str(), m.culled ? "culled " : "visible",
                    m.background ? " background" : "", b.min.x, b.min.y, b.min.z, b.max.x, b.max.y, b.max.z);
    }
    std::printf("culled       %d of %zu meshes\n", cpu.culledMeshes, cpu.posed.meshes.size());
    return 0;
}

class PoseCommand final : public Command {
  public:
    CLI::App* addTo(CLI::App& app) override {
        CLI::App* pose = app.add_subcommand("pose", "Evaluate a job's pose and write its PoseFrame as JSON");
        pose->add_option("job", job_, "Job file (default: the built-in default job)");
        pose->add_option("-o,--output", out_, "Output PoseFrame JSON");
        pose->add_option("--poses", stream_.poses, "A pose stream (as render --poses): write the PoseFrame frame --frame uses");
        pose->add_option("--frame", stream_.frame, "With --poses: the frame N (at t = N/fps)")->check(CLI::NonNegativeNumber);
        pose->add_option("--fps", stream_.fps, "With --poses: frames per second (default 24)");
        pose->add_option("--frame-step", stream_.frameStep, "With --poses: the sequence's STEP (default 1): the previous frame is N - STEP")
            ->check(CLI::PositiveNumber);
        pose->add_option("--character", stream_.character, "NAME|INDEX: the character whose pose to write (required for a job of several)");
        pose->add_flag("--poses-hold-last", stream_.holdLast, "With --poses: hold the last pose over a gap, as render --poses-hold-last");
        return pose;
    }
    int run() override { return commandPose(job_, out_, stream_); }

  private:
    std::string job_, out_ = "pose.json";
    PoseStreamOptions stream_;
};

class ExportSceneCommand final : public Command {
  public:
    CLI::App* addTo(CLI::App& app) override {
        CLI::App* exportCmd = app.add_subcommand(
            "export-scene", "Write a scene as .glb, its environment as .exr and job.json, for a GPU backend");
        exportCmd->add_option("scene", scene_, "builtin:human or a glTF file (default: the job's scene)");
        exportCmd->add_option("--job", job_, "Job whose environment, camera and settings go into job.json");
        exportCmd->add_option("-o,--output", dir_, "Output folder")->required();
        exportCmd->add_flag("--ktx2", ktx2_,
                            "Textures as KTX2 (BC7 base colour/emissive sRGB, metallic-roughness/occlusion "
                            "linear, BC5 normals; full mip chains) instead of PNG");
        return exportCmd;
    }
    int run() override { return commandExportScene(scene_, job_, dir_, ktx2_); }

  private:
    std::string scene_, job_, dir_;
    bool ktx2_ = false;
};

class InfoCommand final : public Command {
  public:
    CLI::App* addTo(CLI::App& app) override {
        CLI::App* info = app.add_subcommand("info", "Summarise a scene or job and run its CPU phase (pose, skinning, culling)");
        info->add_option("job-or-scene", arg_, "Job file, .gltf/.glb, or builtin:human (default: the built-in job)");
        return info;
    }
    int run() override { return commandInfo(arg_); }

  private:
    std::string arg_;
};

}  // namespace

std::unique_ptr<Command> poseCommand() { return std::make_unique<PoseCommand>(); }
std::unique_ptr<Command> exportSceneCommand() { return std::make_unique<ExportSceneCommand>(); }
std::unique_ptr<Command> infoCommand() { return std::make_unique<InfoCommand>(); }

}  // namespace ohref::ref
