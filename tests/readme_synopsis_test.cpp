// The README's command synopsis against the binary's own --help: every flag a subcommand takes
// is in the synopsis, and the synopsis names no flag the subcommand does not take.

#include <gtest/gtest.h>

#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "test_support.h"

namespace odibr {
namespace {

using namespace test;

// The flags (--name) in a text.
std::set<std::string> flagsIn(const std::string& text) {
    std::set<std::string> flags;
    const std::regex flag("--[a-z][a-z0-9-]*");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), flag);
         it != std::sregex_iterator(); ++it) {
        flags.insert(it->str());
    }
    return flags;
}

// Per subcommand, the flags its lines of the README's "## Commands" block name. A line
// "NAME = [--flag ...]" in the block defines a group of flags that a command line takes by
// naming [NAME].
std::map<std::string, std::set<std::string>> readmeSynopsis() {
    const std::string readme = readText(std::string(ODIBR_SOURCE_DIR) + "/README.md");
    const auto start = readme.find("## Commands\n\n```sh\n");
    const auto end = readme.find("```", start + 20);
    const std::string text = readme.substr(start, end - start);
    const std::regex group_line("^([A-Z]+) = (.*)");
    std::map<std::string, std::set<std::string>> groups;
    {
        std::istringstream block(text);
        std::string line, group;
        while (std::getline(block, line)) {
            std::smatch m;
            if (std::regex_search(line, m, group_line)) {
                group = m[1];
            } else if (line.rfind("odibr ", 0) == 0) {
                group.clear();
            }
            if (group.empty()) continue;
            for (const std::string& f : flagsIn(line)) groups[group].insert(f);
        }
    }
    std::istringstream block(text);
    std::map<std::string, std::set<std::string>> synopsis;
    std::string line, command;
    while (std::getline(block, line)) {
        std::smatch m;
        if (std::regex_search(line, m, std::regex("^odibr ([a-z]+)"))) command = m[1];
        if (std::regex_search(line, group_line)) command.clear();
        if (command.empty()) continue;
        for (const std::string& f : flagsIn(line)) synopsis[command].insert(f);
        for (const auto& [name, flags] : groups) {
            if (line.find("[" + name + "]") != std::string::npos) {
                synopsis[command].insert(flags.begin(), flags.end());
            }
        }
    }
    return synopsis;
}

TEST(Readme, SynopsisNamesEveryFlagOfEverySubcommand) {
    const auto synopsis = readmeSynopsis();
    ASSERT_GE(synopsis.size(), 10u);
    for (const auto& [command, flags] : synopsis) {
        const auto help = runOdibr(command + " --help");
        ASSERT_EQ(help.exit_code, 0) << command;
        std::set<std::string> taken = flagsIn(help.out);
        taken.erase("--help");
        for (const std::string& f : taken) {
            EXPECT_TRUE(flags.count(f)) << "odibr " << command << " takes " << f
                                        << ", which the README's synopsis leaves out";
        }
        for (const std::string& f : flags) {
            EXPECT_TRUE(taken.count(f)) << "the README's synopsis gives odibr " << command << " "
                                        << f << ", which --help does not know";
        }
    }
}

}  // namespace
}  // namespace odibr
