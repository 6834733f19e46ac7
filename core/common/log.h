#pragma once
// Core code logs through a sink the application provides (stderr in headless runs, the alert
// panel in the GUI, a list in tests). No global logger.
//
// Thread contract: sinks must be thread-safe; Logger is a cheap value that forwards to one.

#include <string>
#include <string_view>

namespace parallax {

enum class LogLevel { kDebug, kInfo, kWarning, kError };

class LogSink {
 public:
  virtual ~LogSink() = default;
  virtual void write(LogLevel level, std::string_view component, std::string_view message) = 0;
};

/// Writes "[level] component: message" lines to stderr, thread-safe.
class StderrLogSink final : public LogSink {
 public:
  explicit StderrLogSink(LogLevel min_level = LogLevel::kInfo) : min_level_(min_level) {}
  void write(LogLevel level, std::string_view component, std::string_view message) override;

 private:
  LogLevel min_level_;
};

/// Discards everything; the default for components constructed without a sink.
class NullLogSink final : public LogSink {
 public:
  void write(LogLevel, std::string_view, std::string_view) override {}
};

class Logger {
 public:
  Logger();  // logs nowhere
  Logger(LogSink& sink, std::string component) : sink_(&sink), component_(std::move(component)) {}
  void debug(std::string_view m) const { sink_->write(LogLevel::kDebug, component_, m); }
  void info(std::string_view m) const { sink_->write(LogLevel::kInfo, component_, m); }
  void warning(std::string_view m) const { sink_->write(LogLevel::kWarning, component_, m); }
  void error(std::string_view m) const { sink_->write(LogLevel::kError, component_, m); }

 private:
  LogSink* sink_;
  std::string component_;
};

const char* toString(LogLevel level);

}  // namespace parallax
