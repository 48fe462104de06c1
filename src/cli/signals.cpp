#include "signals.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <csignal>
#include <initializer_list>

namespace dremcli {

namespace {
volatile std::sig_atomic_t g_stop_signal = 0;
int g_pipe[2] = {-1, -1};

void on_stop_signal(int sig) {
  g_stop_signal = sig;
  if (g_pipe[1] >= 0) {
    const char c = 1;
    [[maybe_unused]] const auto n = ::write(g_pipe[1], &c, 1);
  }
}
}  // namespace

void install_stop_handlers() {
  if (g_pipe[0] < 0 && ::pipe2(g_pipe, O_CLOEXEC | O_NONBLOCK) != 0) g_pipe[0] = g_pipe[1] = -1;
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaction(sig, &sa, nullptr);
}

bool stop_requested() {
  return g_stop_signal != 0;
}

int stop_fd() {
  return g_pipe[0];
}

void reraise_stop_signal() {
  const int sig = g_stop_signal;
  if (sig == 0) return;
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

}  // namespace dremcli
