#include "core/common/log.h"

#include <cstdio>
#include <mutex>

namespace parallax {
namespace {
NullLogSink& nullSink() {
  static NullLogSink sink;  // stateless, so sharing it hides no state
  return sink;
}
std::mutex& stderrMutex() {
  static std::mutex m;
  return m;
}
}  // namespace

Logger::Logger() : sink_(&nullSink()) {}

const char* toString(LogLevel level) {
  switch (level) {
    case LogLevel::kDebug: return "debug";
    case LogLevel::kInfo: return "info";
    case LogLevel::kWarning: return "warning";
    case LogLevel::kError: return "error";
  }
  return "?";
}

void StderrLogSink::write(LogLevel level, std::string_view component, std::string_view message) {
  if (level < min_level_) return;
  std::lock_guard lock(stderrMutex());
  std::fprintf(stderr, "[%s] %.*s: %.*s\n", toString(level), static_cast<int>(component.size()),
               component.data(), static_cast<int>(message.size()), message.data());
}

}  // namespace parallax
