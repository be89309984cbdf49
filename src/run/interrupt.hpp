#pragma once
// SIGTERM / SIGINT during `shockdem run` (a cluster scheduler's kill, Ctrl-C): the first signal is recorded and
// the runner finishes the current stretch of steps, writes a checkpoint and the last snapshot, and stops with
// shockdem::Interrupted (exit 128 + signal, one line). The handler restores the default action at once, so a
// second signal ends the process immediately.
namespace shockdem::run {

class SignalGuard {
public:
    SignalGuard();   // installs the handlers (and clears a signal recorded earlier)
    ~SignalGuard();  // restores the previous handlers
    SignalGuard(const SignalGuard&) = delete;
    SignalGuard& operator=(const SignalGuard&) = delete;
    // The signal received since construction, 0 if none.
    static int pending();
};

} // namespace shockdem::run
