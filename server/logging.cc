#include "logging.h"

#include <atomic>
#include <cmath>

#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

namespace geodesic::server {
namespace {

std::atomic<LogFormat> g_format{LogFormat::kText};

void AppendJsonString(std::string_view s, std::string* out) {
  out->push_back('"');
  for (char c : s) {
    switch (c) {
      case '"':
        *out += "\\\"";
        break;
      case '\\':
        *out += "\\\\";
        break;
      case '\n':
        *out += "\\n";
        break;
      case '\r':
        *out += "\\r";
        break;
      case '\t':
        *out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          *out += fmt::format("\\u{:04x}", static_cast<unsigned>(static_cast<unsigned char>(c)));
        } else {
          out->push_back(c);
        }
    }
  }
  out->push_back('"');
}

// Text values are quoted only when they contain spaces or quotes, so `k=v` stays greppable.
void AppendTextString(std::string_view s, std::string* out) {
  if (!s.empty() && s.find_first_of(" \"=\t\n") == std::string_view::npos) {
    *out += s;
  } else {
    AppendJsonString(s, out);
  }
}

void AppendValue(const LogValue& value, LogFormat format, std::string* out) {
  if (const auto* s = std::get_if<std::string>(&value)) {
    format == LogFormat::kJson ? AppendJsonString(*s, out) : AppendTextString(*s, out);
  } else if (const auto* d = std::get_if<double>(&value)) {
    if (std::isfinite(*d)) {
      *out += fmt::format("{:.6g}", *d);
    } else {
      // JSON has no NaN/Inf literals.
      format == LogFormat::kJson ? AppendJsonString(fmt::format("{}", *d), out)
                                 : void(*out += fmt::format("{}", *d));
    }
  } else if (const auto* i = std::get_if<std::int64_t>(&value)) {
    *out += fmt::format("{}", *i);
  } else {
    *out += std::get<bool>(value) ? "true" : "false";
  }
}

}  // namespace

void ConfigureLogging(spdlog::level::level_enum level, LogFormat format) {
  g_format.store(format);
  auto logger = spdlog::stderr_logger_mt("geodesic_server");
  spdlog::set_default_logger(logger);
  spdlog::set_level(level);
  spdlog::flush_on(spdlog::level::trace);  // one line per request must survive a SIGKILL
  if (format == LogFormat::kJson) {
    // The message is already the JSON members after "time" and "level".
    spdlog::set_pattern(R"({"time":"%Y-%m-%dT%H:%M:%S.%fZ","level":"%l",%v})",
                        spdlog::pattern_time_type::utc);
  } else {
    spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%fZ %L %v", spdlog::pattern_time_type::utc);
  }
}

LogFormat CurrentLogFormat() { return g_format.load(); }

std::string RenderEvent(std::string_view event, const std::vector<LogField>& fields) {
  const LogFormat format = CurrentLogFormat();
  std::string out;
  if (format == LogFormat::kJson) {
    out += "\"event\":";
    AppendJsonString(event, &out);
    for (const auto& [key, value] : fields) {
      out += ',';
      AppendJsonString(key, &out);
      out += ':';
      AppendValue(value, format, &out);
    }
  } else {
    out += event;
    for (const auto& [key, value] : fields) {
      out += ' ';
      out += key;
      out += '=';
      AppendValue(value, format, &out);
    }
  }
  return out;
}

void LogEvent(spdlog::level::level_enum level, std::string_view event,
              const std::vector<LogField>& fields) {
  if (!spdlog::should_log(level)) return;
  spdlog::log(level, "{}", RenderEvent(event, fields));
}

RequestLog::RequestLog(std::string_view rpc, std::string peer)
    : start_(std::chrono::steady_clock::now()) {
  fields_.emplace_back("rpc", std::string(rpc));
  fields_.emplace_back("peer", std::move(peer));
}

RequestLog::~RequestLog() {
  std::vector<LogField> fields;
  fields.reserve(fields_.size() + 1);
  for (const auto& [key, value] : fields_) fields.emplace_back(key, value);
  fields.emplace_back("duration_ms", ElapsedSeconds() * 1e3);
  LogEvent(error_ ? spdlog::level::warn : spdlog::level::info, "request", fields);
}

void RequestLog::Set(std::string_view key, LogValue value) {
  for (auto& [k, v] : fields_) {
    if (k == key) {
      v = std::move(value);
      return;
    }
  }
  fields_.emplace_back(std::string(key), std::move(value));
}

void RequestLog::SetStatus(std::string_view code_name, std::string message) {
  Set("code", std::string(code_name));
  error_ = code_name != "OK";
  if (error_) Set("error", std::move(message));
}

double RequestLog::ElapsedSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

}  // namespace geodesic::server
