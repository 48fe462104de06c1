// Stopping cleanly on SIGINT, SIGTERM or SIGHUP: the handler only records the signal; the
// streaming loops check stop_requested(), write out the complete rows they hold, and then end
// the process by the same signal (so the caller sees it as killed by that signal).
#pragma once

namespace dremcli {

// Installs the handlers (without SA_RESTART, so a blocked read() returns EINTR).
void install_stop_handlers();
// Whether a stop signal has arrived.
bool stop_requested();
// A descriptor that becomes readable when a stop signal arrives (-1 before the handlers are
// installed): wait on it together with the input, so a signal cannot slip in between a check of
// stop_requested() and a blocking read().
int stop_fd();
// Restores the default action of the signal that arrived and raises it again. Returns only if
// no signal arrived.
void reraise_stop_signal();

}  // namespace dremcli
