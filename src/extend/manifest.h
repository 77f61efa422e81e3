#pragma once
// Progress of an extension job: each writer (the unsharded run, a shard, an MPI job's rank 0)
// keeps its own list of finished views in DIR, rewritten atomically after every view, so that
// concurrent shards never write the same file. A view counts as finished when some list of
// this job names it and its files are all there.

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "odibr/camera_json.h"
#include "odibr/extend.h"

namespace odibr {

// "extend-done.json" or "extend-done-shard-I-of-N.json".
[[nodiscard]] std::string manifestName(const Shard& shard);

// Names of the finished views of the job `fingerprint` in DIR; throws odibr::Error when a
// progress file there belongs to another job or is malformed.
[[nodiscard]] std::set<std::string> finishedViews(const std::filesystem::path& dir,
                                                  const std::string& fingerprint,
                                                  const std::vector<CameraEntry>& cameras);

class Manifest {
  public:
    // Starts from what the writer's file already records.
    Manifest(std::filesystem::path dir, std::string fingerprint, const Shard& shard);
    void record(const std::string& name);
    [[nodiscard]] const std::filesystem::path& file() const { return m_file; }

  private:
    void write() const;

    std::filesystem::path m_file;
    std::string m_fingerprint;
    std::set<std::string> m_done;
};

// Removes what a killed process left behind while writing these views' files or this progress
// file (the temporaries of atomic writes); no other process writes them.
void removeStaleTemporaries(const std::filesystem::path& dir, const std::vector<std::string>& views,
                            const std::string& manifest_name);

}  // namespace odibr
