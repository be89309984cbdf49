#include "run/interrupt.hpp"

#include <csignal>

namespace shockdem::run {
namespace {

volatile std::sig_atomic_t g_signal = 0;
struct sigaction g_old_term, g_old_int;

extern "C" void on_signal(int sig) {
    g_signal = sig;
    // A second signal takes the default action (terminate) at once.
    std::signal(SIGTERM, SIG_DFL);
    std::signal(SIGINT, SIG_DFL);
}

} // namespace

SignalGuard::SignalGuard() {
    g_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;  // file writes in progress continue
    sigaction(SIGTERM, &sa, &g_old_term);
    sigaction(SIGINT, &sa, &g_old_int);
}

SignalGuard::~SignalGuard() {
    sigaction(SIGTERM, &g_old_term, nullptr);
    sigaction(SIGINT, &g_old_int, nullptr);
}

int SignalGuard::pending() { return static_cast<int>(g_signal); }

} // namespace shockdem::run
