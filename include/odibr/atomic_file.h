#pragma once
// Every file odibr writes appears complete or not at all: it is written under a temporary
// name in the same folder and renamed over the target only when writing succeeded.

#include <filesystem>
#include <functional>
#include <set>
#include <string>

namespace odibr {

// The temporary beside `target`: ".<stem>.tmp-<host>-<pid>-<n><extension>", unique to this
// process and call also where several machines share the folder (shards of a cluster job).
[[nodiscard]] std::filesystem::path temporaryFor(const std::filesystem::path& target);

// Calls write(temporary) and renames the temporary onto target; on failure the temporary
// is removed and the exception propagates. The temporary keeps target's extension so that
// format-by-extension writers (image codecs) pick the right format.
void writeAtomically(const std::filesystem::path& target,
                     const std::function<void(const std::filesystem::path& temporary)>& write);

void writeTextAtomically(const std::filesystem::path& target, const std::string& text);

// Removes the temporaries in `dir` that temporaryFor() named for targets with these stems: what
// a writer killed hard (SIGKILL, a lost machine) leaves behind. Only for a folder whose writers
// of those targets have all ended.
void removeTemporariesOf(const std::filesystem::path& dir, const std::set<std::string>& stems);

}  // namespace odibr
