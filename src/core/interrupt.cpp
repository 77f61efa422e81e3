#include "odibr/interrupt.h"

#include <signal.h>

#include <atomic>
#include <cstring>

namespace odibr {

namespace {

// Written from a signal handler: a lock-free atomic is the only kind of shared state that is
// safe there.
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

void recordSignal(int signal) {
    g_signal.store(signal, std::memory_order_relaxed);
}

std::string signalName(int signal) {
    if (signal == SIGINT) return "SIGINT";
    if (signal == SIGTERM) return "SIGTERM";
    return "signal " + std::to_string(signal);
}

}  // namespace

Interrupted::Interrupted(int signal)
    : m_signal(signal), m_message("interrupted by " + signalName(signal)) {}

void installInterruptHandlers() {
    struct sigaction action;
    std::memset(&action, 0, sizeof action);
    action.sa_handler = recordSignal;
    sigemptyset(&action.sa_mask);
    // SA_RESTART: file writes in progress complete rather than fail with EINTR.
    action.sa_flags = SA_RESTART | SA_RESETHAND;
    for (const int signal : {SIGINT, SIGTERM}) sigaction(signal, &action, nullptr);
}

int interruptSignal() {
    return g_signal.load(std::memory_order_relaxed);
}

void throwIfInterrupted() {
    if (const int signal = interruptSignal()) throw Interrupted(signal);
}

void requestInterrupt(int signal) {
    g_signal.store(signal, std::memory_order_relaxed);
}

}  // namespace odibr
