// odibr: offline depth-image-based rendering.
// Exit codes: 0 success, 2 bad input (odibr::Error, bad options), 1 internal failure.

#include <iostream>
#include <vector>

#include "commands.h"
#include "odibr/error.h"

int main(int argc, char** argv) {
    CLI::App app{"odibr: offline depth-image-based rendering of light fields"};
    app.require_subcommand(1);
    const std::vector<odibr::cli::Subcommand> subcommands = {
        odibr::cli::addInfo(app), odibr::cli::addRender(app), odibr::cli::addEval(app)};
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 2;
    }
    try {
        for (const auto& sub : subcommands) {
            if (sub.app->parsed()) return sub.run();
        }
        return 2;
    } catch (const odibr::Error& e) {
        std::cerr << "odibr: error: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "odibr: internal error: " << e.what() << "\n";
        return 1;
    }
}
