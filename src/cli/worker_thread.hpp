// A worker thread of the drem command (the CSV reader and writer threads) that never receives the
// stop signals: SIGINT, SIGTERM and SIGHUP are for the main thread, which stops the run.
#pragma once

#include <pthread.h>
#include <signal.h>

#include <initializer_list>
#include <thread>
#include <utility>

namespace dremcli {

template <class F>
std::thread start_worker_thread(F&& body) {
  sigset_t stop, old;
  sigemptyset(&stop);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&stop, sig);
  pthread_sigmask(SIG_BLOCK, &stop, &old);  // the new thread inherits the mask
  std::thread t(std::forward<F>(body));
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  return t;
}

}  // namespace dremcli
