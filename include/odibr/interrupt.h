#pragma once
// Stopping on SIGINT and SIGTERM. The handler only records the signal; long loops (the tiles of
// a render, the views of an extension job, the cameras of a light field being loaded) call
// throwIfInterrupted() between units of work. The exception then unwinds through the atomic
// writers, which remove their temporaries, so that only complete files remain, and the command
// line exits with 128 + the signal's number (130 for SIGINT, 143 for SIGTERM).

#include <exception>
#include <string>

namespace odibr {

class Interrupted : public std::exception {
  public:
    explicit Interrupted(int signal);
    [[nodiscard]] int signal() const { return m_signal; }
    [[nodiscard]] int exitCode() const { return 128 + m_signal; }
    [[nodiscard]] const char* what() const noexcept override { return m_message.c_str(); }

  private:
    int m_signal;
    std::string m_message;
};

// Records SIGINT and SIGTERM from now on. The handlers reset themselves: a second signal ends
// the process at once, for when stopping cleanly takes too long.
void installInterruptHandlers();

// The signal recorded so far, 0 when none.
[[nodiscard]] int interruptSignal();

// Throws Interrupted once a signal has been recorded.
void throwIfInterrupted();

// Records `signal` as if it had arrived, or forgets it (0): for tests and for programs that
// embed the library and stop it their own way.
void requestInterrupt(int signal);

}  // namespace odibr
