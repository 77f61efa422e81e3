// odibr: offline depth-image-based rendering.
// Exit codes: 0 success, 2 bad input (odibr::Error, bad options), 1 internal failure,
// 128 + the signal's number when stopped by SIGINT (130) or SIGTERM (143).

#if __has_include(<malloc.h>)
#include <malloc.h>
#endif

#include <algorithm>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "commands.h"
#include "odibr/error.h"
#include "odibr/interrupt.h"
#include "options.h"

namespace {

// Every error is one line on stderr, whatever the file names and values in it hold.
std::string oneLine(const std::string& message) {
    std::string line;
    for (const char c : message) {
        if (c == '\n') {
            line += "\\n";
        } else if ((unsigned char)(c) < 0x20 || c == 0x7f) {
            line += '?';
        } else {
            line += c;
        }
    }
    return line;
}

// A renderer allocates the same large buffers (films, surfels, decoded frames) for every view
// and frame. glibc serves large blocks from fresh mapped pages and returns them on free, so
// every frame paid again for page faults and the kernel's zeroing (measured: 18 % of a
// 1080p video frame). Kept in the heap, the next frame's buffers reuse them.
void keepFreedMemoryForReuse() {
#ifdef M_MMAP_MAX
    mallopt(M_MMAP_MAX, 0);
    mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());
#endif
}

// "info, render, …": the subcommands' names, for a user who named a wrong one.
std::string namesOf(const std::vector<odibr::cli::Subcommand>& subcommands) {
    std::string names;
    for (const auto& sub : subcommands) names += (names.empty() ? "" : ", ") + sub.app->get_name();
    return names;
}

}  // namespace

int main(int argc, char** argv) {
    keepFreedMemoryForReuse();
    CLI::App app{"odibr: offline depth-image-based rendering of light fields", "odibr"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string("odibr ") + ODIBR_VERSION);
    const std::vector<odibr::cli::Subcommand> subcommands = {
        odibr::cli::addInfo(app),     odibr::cli::addRender(app),  odibr::cli::addEval(app),
        odibr::cli::addRig(app),      odibr::cli::addSynth(app),   odibr::cli::addLattice(app),
        odibr::cli::addCoverage(app), odibr::cli::addExtend(app),  odibr::cli::addPlay(app),
        odibr::cli::addAnalyze(app),  odibr::cli::addConvert(app), odibr::cli::addBlender(app)};
    if (argc < 2) {
        std::cerr << app.help() << "\n";
        return 2;
    }
    const std::string first = argv[1];
    const bool known = std::any_of(subcommands.begin(), subcommands.end(),
                                   [&](const auto& sub) { return sub.app->get_name() == first; });
    if (!first.empty() && first[0] != '-' && !known) {
        std::cerr << "odibr: error: unknown subcommand '" << oneLine(first) << "'; expected one of "
                  << namesOf(subcommands) << " (odibr --help)\n";
        return 2;
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) return app.exit(e);  // --help
        std::cerr << "odibr: error: " << oneLine(e.what()) << "\n";
        return 2;
    }
    try {
        for (const auto& sub : subcommands) {
            if (!sub.app->parsed()) continue;
            const int status = sub.run();
            // The status tells a caller that a signal came, even one after the run's last check.
            odibr::throwIfInterrupted();
            return status;
        }
        return 2;
    } catch (const odibr::Interrupted& e) {
        std::cerr << "odibr: " << e.what() << "; nothing is left half-written\n";
        return e.exitCode();
    } catch (const odibr::Error& e) {
        // The library names its option fields; the user knows them by their flags.
        const std::string flag = odibr::cli::flagOf(e.field());
        const std::string message =
            flag == e.field() ? e.what()
                              : odibr::Error(e.file(), flag, e.value(), e.reason()).what();
        std::cerr << "odibr: error: " << oneLine(message) << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "odibr: internal error: " << oneLine(e.what()) << "\n";
        return 1;
    }
}
