// ref/app/main.cpp: the `ohref` command line (docs/cli.md).
//
// Builds the CLI11 app, lets each command (ref/app/commands.h, one file each) add its
// subcommand, parses, runs the chosen one, and turns errors into exit codes.
//
// Every command that takes a JOB uses the built-in default job (builtin:human in
// builtin:studio) when none is given. Bad input ends as "ohref: <file>: <place>: <problem>"
// on stderr and exit code 2; outputs are written atomically, so a failed run leaves no file.
#include "ref/app/commands.h"
#include "ref/io/atomic_file.h"
#include "ref/io/error.h"
#include "ref/io/image_library.h"
#include "ref/scene/limits.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <vector>

namespace ohref::ref {
namespace {

int run(int argc, char** argv) {
    CLI::App app{"ohref: the CPU reference renderer of the OpenHuman frame"};
    app.require_subcommand(1);

    app.set_version_flag("--version", std::string("ohref ") + OHREF_VERSION);
    bool allowOutsideUris = false;
    app.add_flag("--allow-outside-uris", allowOutsideUris,
                 "Let a glTF read files outside its own folder (absolute paths, ..); URLs are never read");
    app.fallthrough();  // the flag may follow the command too (set before the subcommands, which inherit it)

    // In the order the help lists them.
    std::vector<std::unique_ptr<Command>> commands;
    commands.push_back(renderCommand());
    commands.push_back(passesCommand());
    commands.push_back(passCommand());
    commands.push_back(benchCommand());
    commands.push_back(poseCommand());
    commands.push_back(exportSceneCommand());
    commands.push_back(infoCommand());
    commands.push_back(textureCommand());
    commands.push_back(checkVisibilityCommand());
    commands.push_back(checkShadowsCommand());
    commands.push_back(diffCommand());
    commands.push_back(goldenCommand());
    std::vector<CLI::App*> subcommands;
    for (const std::unique_ptr<Command>& command : commands) subcommands.push_back(command->addTo(app));

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : kExitBadInput;
    }
    setAllowUrisOutsideAssetFolder(allowOutsideUris);
    for (std::size_t i = 0; i < commands.size(); ++i)
        if (*subcommands[i]) return commands[i]->run();
    return kExitBadInput;
}

}  // namespace
}  // namespace ohref::ref

int main(int argc, char** argv) {
    ohref::ref::installInterruptHandlers();  // SIGINT/SIGTERM: exit 130/143, no partial output
    try {
        return ohref::ref::run(argc, argv);
    } catch (const ohref::InputError& e) {
        std::fprintf(stderr, "ohref: %s\n", e.what());
        return ohref::kExitBadInput;
    } catch (const ohref::ref::MissingLibraryError& e) {
        std::fprintf(stderr, "ohref: %s\n", e.what());  // an incomplete installation: exit 3, not bad input
        return ohref::kExitInternal;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "ohref: internal error: %s\n", e.what());
        return ohref::kExitInternal;
    }
}
