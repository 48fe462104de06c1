// Running the built drem command from a test: arguments, standard input, environment and working
// directory in; exit code (or signal), standard output and standard error out. Also a temporary
// directory per test and small file helpers.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#ifndef DREM_EXE
#error "DREM_EXE (path of the drem executable) must be defined"
#endif

namespace dremtest {

namespace fs = std::filesystem;

struct RunResult {
  int exit_code = -1;  // -1 when killed by a signal
  int signal = 0;
  std::string out;
  std::string err;
  long max_rss_kb = 0;
};

struct RunOptions {
  std::string stdin_data{};
  bool close_stdin = true;  // stdin is a pipe with stdin_data, then closed
  std::vector<std::pair<std::string, std::string>> env{};  // added to the environment
  std::optional<fs::path> cwd{};
};

// A running drem with pipes on stdin, stdout and stderr.
class Child {
 public:
  Child(const std::vector<std::string>& args, const RunOptions& opt) {
    ::signal(SIGPIPE, SIG_IGN);  // writing to a child that has exited must not kill the test
    int in[2], out[2], err[2];
    if (::pipe2(in, O_CLOEXEC) || ::pipe2(out, O_CLOEXEC) || ::pipe2(err, O_CLOEXEC)) {
      throw std::runtime_error("pipe failed");
    }
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      ::dup2(in[0], 0);
      ::dup2(out[1], 1);
      ::dup2(err[1], 2);
      for (const auto& [k, v] : opt.env) ::setenv(k.c_str(), v.c_str(), 1);
      if (opt.cwd && ::chdir(opt.cwd->c_str()) != 0) ::_exit(126);
      std::vector<char*> argv;
      static std::string exe = DREM_EXE;
      argv.push_back(exe.data());
      std::vector<std::string> copy = args;
      for (auto& a : copy) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(exe.c_str(), argv.data());
      ::_exit(127);
    }
    ::close(in[0]);
    ::close(out[1]);
    ::close(err[1]);
    in_ = in[1];
    out_ = out[0];
    err_ = err[0];
    ::fcntl(in_, F_SETFL, O_NONBLOCK);
  }
  ~Child() {
    if (pid_ > 0 && !waited_) {
      ::kill(pid_, SIGKILL);
      wait();
    }
    close_fd(in_);
    close_fd(out_);
    close_fd(err_);
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  pid_t pid() const { return pid_; }
  const std::string& out() const { return out_text_; }
  const std::string& err() const { return err_text_; }

  // Queues text for stdin (written while pumping).
  void send(const std::string& s) { pending_ += s; }
  void close_stdin() { close_after_pending_ = true; }

  // Moves data until pred() holds or the timeout passes; returns pred().
  template <class Pred>
  bool pump_until(Pred pred, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!pred()) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return pred();
      if (!pump_once(static_cast<int>(left.count()))) break;  // nothing open any more
    }
    return pred();
  }

  // Pumps until stdout and stderr are closed, then reaps the child.
  RunResult finish() {
    pump_until([] { return false; }, std::chrono::minutes(5));
    wait();
    return RunResult{exit_code_, signal_, out_text_, err_text_, max_rss_kb_};
  }

  void wait() {
    if (waited_) return;
    int status = 0;
    struct rusage ru {};
    while (::wait4(pid_, &status, 0, &ru) < 0 && errno == EINTR) {
    }
    waited_ = true;
    max_rss_kb_ = ru.ru_maxrss;
    if (WIFEXITED(status)) exit_code_ = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) signal_ = WTERMSIG(status);
  }

 private:
  static void close_fd(int& fd) {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }

  // One poll round; false when no descriptor is left open.
  bool pump_once(int timeout_ms) {
    if (in_ >= 0 && pending_.empty() && close_after_pending_) close_fd(in_);
    pollfd fds[3];
    int n = 0;
    int idx_in = -1, idx_out = -1, idx_err = -1;
    if (in_ >= 0 && !pending_.empty()) {
      idx_in = n;
      fds[n++] = {in_, POLLOUT, 0};
    }
    if (out_ >= 0) {
      idx_out = n;
      fds[n++] = {out_, POLLIN, 0};
    }
    if (err_ >= 0) {
      idx_err = n;
      fds[n++] = {err_, POLLIN, 0};
    }
    if (n == 0) return false;
    if (::poll(fds, static_cast<nfds_t>(n), timeout_ms) <= 0) return true;
    if (idx_in >= 0 && (fds[idx_in].revents & (POLLOUT | POLLERR | POLLHUP))) {
      const ssize_t w = ::write(in_, pending_.data(), pending_.size());
      if (w > 0) {
        pending_.erase(0, static_cast<std::size_t>(w));
      } else if (w < 0 && errno != EAGAIN && errno != EINTR) {
        pending_.clear();  // the child closed its stdin (EPIPE)
        close_fd(in_);
      }
    }
    const auto drain = [](int& fd, short revents, std::string& text) {
      if (!(revents & (POLLIN | POLLHUP | POLLERR))) return;
      char buf[65536];
      const ssize_t r = ::read(fd, buf, sizeof buf);
      if (r > 0) {
        text.append(buf, static_cast<std::size_t>(r));
      } else if (r == 0 || (errno != EAGAIN && errno != EINTR)) {
        close_fd(fd);
      }
    };
    if (idx_out >= 0) drain(out_, fds[idx_out].revents, out_text_);
    if (idx_err >= 0) drain(err_, fds[idx_err].revents, err_text_);
    return true;
  }

  pid_t pid_ = -1;
  int in_ = -1, out_ = -1, err_ = -1;
  std::string pending_;
  bool close_after_pending_ = false;
  std::string out_text_, err_text_;
  bool waited_ = false;
  int exit_code_ = -1;
  int signal_ = 0;
  long max_rss_kb_ = 0;
};

inline RunResult run_drem(const std::vector<std::string>& args, const RunOptions& opt = {}) {
  ::signal(SIGPIPE, SIG_IGN);
  Child c(args, opt);
  c.send(opt.stdin_data);
  if (opt.close_stdin) c.close_stdin();
  return c.finish();
}

// A fresh directory, removed with everything in it at the end of the test.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "drem_cli_test_XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }
  fs::path operator/(const std::string& name) const { return path_ / name; }
  // Writes text (binary, exactly) to NAME in the directory; returns its path as a string.
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = path_ / name;
    std::ofstream f(p, std::ios::binary);
    f << text;
    return p.string();
  }

 private:
  fs::path path_;
};

inline std::string read_file(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

inline std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
  return n;
}

}  // namespace dremtest
