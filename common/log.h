// A small thread-safe logger writing to stderr: "[warn] message".
//
// Modules log through these functions; tests may capture the lines with SetLogSink.
#pragma once

#include <functional>
#include <string>

namespace brhpo {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarn = 2, kError = 3, kOff = 4 };

// Messages below this level are dropped. Default: kInfo.
void SetLogLevel(LogLevel level);
LogLevel GetLogLevel();

// Replaces the output (default: stderr). Pass nullptr to restore stderr. The sink receives
// the level and the message without the prefix or newline.
void SetLogSink(std::function<void(LogLevel, const std::string&)> sink);

void Log(LogLevel level, const std::string& message);
inline void LogDebug(const std::string& m) { Log(LogLevel::kDebug, m); }
inline void LogInfo(const std::string& m) { Log(LogLevel::kInfo, m); }
inline void LogWarn(const std::string& m) { Log(LogLevel::kWarn, m); }
inline void LogError(const std::string& m) { Log(LogLevel::kError, m); }

}  // namespace brhpo
