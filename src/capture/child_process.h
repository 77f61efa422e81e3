#pragma once
// A program run as a child process whose output (stdout and stderr together) is read line by
// line. The child dies with odibr (it is sent SIGKILL when its parent ends, however that
// happens), and is stopped when the object is destroyed before it finished.

#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace odibr {

// The program's path: `name` itself when it holds a '/', else the first executable of that name
// on PATH; nothing when there is none.
[[nodiscard]] std::optional<std::filesystem::path> findProgram(const std::string& name);

class ChildProcess {
  public:
    // Starts `program` with `arguments` (argv[1...]); throws odibr::Error when it cannot.
    ChildProcess(const std::filesystem::path& program, const std::vector<std::string>& arguments);
    ~ChildProcess();
    ChildProcess(const ChildProcess&) = delete;
    ChildProcess& operator=(const ChildProcess&) = delete;

    // The next line of output without its newline; nothing once the child closed its output.
    // Waits for it, checking for SIGINT/SIGTERM (throwIfInterrupted) in between.
    [[nodiscard]] std::optional<std::string> nextLine();
    // Waits for the child to end: its exit status, or 128 + the signal that ended it.
    int wait();

  private:
    pid_t m_pid = -1;
    int m_output = -1;
    std::string m_buffer;
    bool m_closed = false;
};

}  // namespace odibr
