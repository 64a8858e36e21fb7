// ref/app/commands.h: the `ohref` subcommands (docs/cli.md), one file each in ref/app/.
//
// A command adds its CLI11 subcommand to the app, its options bound to the command's own
// fields, and runs it once the parse has chosen it. ref/app/main.cpp adds them in the order the
// help lists them, parses, and runs the one chosen; errors are exceptions (InputError: exit 2),
// a command's own verdict is its return value.
#pragma once

#include <memory>

namespace CLI {
class App;
}

namespace ohref::ref {

class Command {
  public:
    virtual ~Command() = default;
    // Adds the subcommand (and any of its own) to `app`; returns it.
    virtual CLI::App* addTo(CLI::App& app) = 0;
    // Runs it, after a parse that chose it; returns the exit code.
    virtual int run() = 0;
};

std::unique_ptr<Command> renderCommand();           // render, and sequences with --frames (render_command.cpp)
std::unique_ptr<Command> passesCommand();           // passes (passes_command.cpp)
std::unique_ptr<Command> passCommand();             // pass (passes_command.cpp; its core: pass_command.h)
std::unique_ptr<Command> benchCommand();            // bench (bench_command.cpp)
std::unique_ptr<Command> poseCommand();             // pose (info_command.cpp)
std::unique_ptr<Command> exportSceneCommand();      // export-scene (info_command.cpp)
std::unique_ptr<Command> infoCommand();             // info (info_command.cpp)
std::unique_ptr<Command> textureCommand();          // texture (texture_command.cpp)
std::unique_ptr<Command> checkVisibilityCommand();  // check-visibility (check_commands.cpp)
std::unique_ptr<Command> checkShadowsCommand();     // check-shadows (check_commands.cpp)
std::unique_ptr<Command> diffCommand();             // diff (diff_command.cpp)
std::unique_ptr<Command> goldenCommand();           // golden check, update, merge (golden_command.cpp)

}  // namespace ohref::ref
