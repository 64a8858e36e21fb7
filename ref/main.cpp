// ref/main.cpp: the `ohref` command line.
#include "ref/error.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
    CLI::App app{"ohref: the CPU reference renderer of the OpenHuman frame"};
    app.require_subcommand(1);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : ohref::kExitBadInput;
    } catch (const ohref::InputError& e) {
        std::fprintf(stderr, "ohref: %s\n", e.what());
        return ohref::kExitBadInput;
    }
    return 0;
}
