#pragma once
// A real geodesic_server process for the tests that measure the process itself (its resident
// memory, its exit after SIGTERM): started on 127.0.0.1:<free port> with --log-format json, its
// log lines collected, its peak RSS read from /proc.

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <grpcpp/grpcpp.h>

extern char** environ;

namespace geodesic::server::testing {

class ServerProcess {
 public:
  /// Starts GEODESIC_SERVER_BINARY with `args` (after --listen and --log-format); waits for its
  /// "listening" line. ok() is false when it did not start within 30 s.
  explicit ServerProcess(std::vector<std::string> args) {
    std::vector<std::string> argv = {GEODESIC_SERVER_BINARY, "--listen", "127.0.0.1:0",
                                     "--log-format", "json"};
    argv.insert(argv.end(), args.begin(), args.end());
    std::vector<char*> raw;
    for (std::string& a : argv) raw.push_back(a.data());
    raw.push_back(nullptr);
    int pipe_fds[2];
    if (pipe(pipe_fds) != 0) return;
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], 2);
    posix_spawn_file_actions_addclose(&actions, pipe_fds[0]);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    const int rc = posix_spawn(&pid_, raw[0], &actions, nullptr, raw.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    close(pipe_fds[1]);
    if (rc != 0) {
      pid_ = -1;
      close(pipe_fds[0]);
      return;
    }
    reader_ = std::thread([this, fd = pipe_fds[0]] { Pump(fd); });
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (std::chrono::steady_clock::now() < end && port_ == 0 && !eof_) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  ~ServerProcess() {
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGKILL);
      Wait(10);
    }
    if (reader_.joinable()) reader_.join();
  }
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  bool ok() const { return pid_ > 0 && port_ > 0; }
  int port() const { return port_; }
  std::string target() const { return "127.0.0.1:" + std::to_string(port_); }
  pid_t pid() const { return pid_; }

  /// A field of /proc/<pid>/status in MiB ("VmRSS", "VmHWM": the peak).
  double StatusMiB(const std::string& key) const {
    std::ifstream in("/proc/" + std::to_string(pid_) + "/status");
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind(key + ":", 0) == 0) return std::stod(line.substr(key.size() + 1)) / 1024.0;
    }
    return -1;
  }

  void Signal(int sig) const { kill(pid_, sig); }
  /// Waits up to `timeout_s` for the exit; its status (as waitpid), or nullopt.
  std::optional<int> Wait(double timeout_s) {
    const auto end = std::chrono::steady_clock::now() +
                     std::chrono::microseconds(static_cast<long>(timeout_s * 1e6));
    while (true) {
      int status = 0;
      const pid_t r = waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        exited_ = true;
        return status;
      }
      if (std::chrono::steady_clock::now() >= end) return std::nullopt;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  /// Log lines so far that contain `text`.
  std::vector<std::string> LinesWith(const std::string& text) const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::string> out;
    for (const std::string& l : lines_) {
      if (l.find(text) != std::string::npos) out.push_back(l);
    }
    return out;
  }
  std::string Log() const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::string out;
    for (const std::string& l : lines_) out += l + "\n";
    return out;
  }

 private:
  void Pump(int fd) {
    FILE* in = fdopen(fd, "r");
    char* line = nullptr;
    size_t size = 0;
    while (getline(&line, &size, in) > 0) {
      std::string l(line);
      if (!l.empty() && l.back() == '\n') l.pop_back();
      std::lock_guard<std::mutex> lock(mutex_);
      if (port_ == 0 && l.find("\"event\":\"listening\"") != std::string::npos) {
        const size_t at = l.find("\"port\":");
        if (at != std::string::npos) port_ = std::stoi(l.substr(at + 7));
      }
      lines_.push_back(std::move(l));
    }
    free(line);
    fclose(in);
    eof_ = true;
  }

  pid_t pid_ = -1;
  bool exited_ = false;
  std::thread reader_;
  mutable std::mutex mutex_;
  std::vector<std::string> lines_;
  std::atomic<int> port_{0};
  std::atomic<bool> eof_{false};
};

}  // namespace geodesic::server::testing
