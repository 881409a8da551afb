#pragma once
// Structured logging on spdlog: every line is an event name plus key/value fields, rendered as
// `event k=v k=v` (text) or one JSON object per line (json), so that log collectors and tests
// can parse it. Each RPC logs exactly one "request" event (see RequestLog).

#include <chrono>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include <spdlog/common.h>

namespace geodesic::server {

enum class LogFormat { kText, kJson };

/// Configures the default spdlog logger: stderr sink, level, format. Call once at start-up.
void ConfigureLogging(spdlog::level::level_enum level, LogFormat format);

/// The current format (text until ConfigureLogging says otherwise).
LogFormat CurrentLogFormat();

using LogValue = std::variant<std::string, double, std::int64_t, bool>;
using LogField = std::pair<std::string_view, LogValue>;

/// Logs one event with fields at `level`.
void LogEvent(spdlog::level::level_enum level, std::string_view event,
              const std::vector<LogField>& fields);

/// Renders an event in the current format (exposed for tests).
std::string RenderEvent(std::string_view event, const std::vector<LogField>& fields);

/// Collects the fields of one RPC and logs a single "request" line when destroyed:
/// rpc, peer, robot, dof, nodes, outcome, code, duration_ms and any extra fields.
class RequestLog {
 public:
  RequestLog(std::string_view rpc, std::string peer);
  RequestLog(const RequestLog&) = delete;
  RequestLog& operator=(const RequestLog&) = delete;
  ~RequestLog();

  void Set(std::string_view key, LogValue value);
  /// Records the final gRPC status code name and, for errors, its message.
  void SetStatus(std::string_view code_name, std::string message);
  double ElapsedSeconds() const;

 private:
  std::chrono::steady_clock::time_point start_;
  std::vector<std::pair<std::string, LogValue>> fields_;
  bool error_ = false;
};

}  // namespace geodesic::server
