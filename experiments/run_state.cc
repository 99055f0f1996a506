#include "experiments/run_state.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/csv.h"
#include "common/file_util.h"

namespace brhpo::experiments {
namespace {

namespace fs = std::filesystem;

}  // namespace

const char* RunStateName(RunState state) {
  switch (state) {
    case RunState::kPending:
      return "pending";
    case RunState::kRunning:
      return "running";
    case RunState::kDone:
      return "done";
    case RunState::kInterrupted:
      return "interrupted";
    case RunState::kFailed:
      return "failed";
    case RunState::kBroken:
      return "no checkpoint";
  }
  return "?";
}

bool IsLocked(const std::string& dir) {
  const std::string path = dir + "/.lock";
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  bool locked = false;
  if (::flock(fd, LOCK_SH | LOCK_NB) != 0) {
    locked = errno == EWOULDBLOCK;
  } else {
    ::flock(fd, LOCK_UN);
  }
  ::close(fd);
  return locked;
}

int64_t LastStepOf(const std::string& csv_path) {
  std::ifstream in(csv_path, std::ios::binary);
  if (!in) return 0;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  const std::streamoff start = size > 8192 ? size - 8192 : 0;
  in.seekg(start);
  std::string tail(static_cast<size_t>(size - start), '\0');
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  // Complete lines only (a writer may be in the middle of the last one); skip the header.
  const size_t end = tail.rfind('\n');
  if (end == std::string::npos) return 0;
  size_t line_start = tail.rfind('\n', end == 0 ? 0 : end - 1);
  line_start = line_start == std::string::npos || end == 0 ? 0 : line_start + 1;
  if (start == 0 && line_start == 0) return 0;  // the only line is the header
  const std::string line = tail.substr(line_start, end - line_start);
  try {
    size_t used = 0;
    const long long v = std::stoll(line, &used);
    return used > 0 && (used == line.size() || line[used] == ',') ? v : 0;
  } catch (const std::exception&) {
    return 0;
  }
}

double CsvTail::Get(const std::string& name) const {
  for (size_t i = 0; i < header.size() && i < row.size(); ++i) {
    if (header[i] != name) continue;
    try {
      size_t used = 0;
      const double v = std::stod(row[i], &used);
      return used == row[i].size() ? v : std::nan("");
    } catch (const std::exception&) {
      return std::nan("");
    }
  }
  return std::nan("");
}

CsvTail LastRowOf(const std::string& csv_path) {
  CsvTail t;
  std::ifstream in(csv_path, std::ios::binary);
  if (!in) return t;
  std::string first;
  if (!std::getline(in, first)) return t;
  t.header = SplitCsvLine(first);
  in.clear();
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  const std::streamoff start = size > 8192 ? size - 8192 : 0;
  in.seekg(start);
  std::string tail(static_cast<size_t>(size - start), '\0');
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  const size_t end = tail.rfind('\n');
  if (end == std::string::npos || end == 0) return t;
  const size_t nl = tail.rfind('\n', end - 1);
  const size_t line_start = nl == std::string::npos ? 0 : nl + 1;
  if (start == 0 && line_start == 0) return t;  // only the header
  t.row = SplitCsvLine(tail.substr(line_start, end - line_start));
  return t;
}

bool HasCheckpoint(const std::string& dir) {
  std::error_code ec;
  for (fs::directory_iterator it(fs::path(dir) / "checkpoints", ec), end; !ec && it != end;
       it.increment(ec)) {
    if (it->path().extension() == ".ckpt") return true;
  }
  return false;
}

RunStatus ProbeRun(const std::string& dir, int64_t budget, const std::string& exit_file) {
  RunStatus s;
  if (!exit_file.empty()) {
    std::ifstream in(exit_file);
    int code = -1;
    if (in >> code) s.exit_code = code;
  }
  if (!IsDir(dir)) {
    s.state = s.exit_code > 0 ? RunState::kFailed : RunState::kPending;
    return s;
  }
  s.eval_step = LastStepOf(dir + "/eval.csv");
  s.step = std::max(LastStepOf(dir + "/train.csv"), s.eval_step);
  if (IsLocked(dir)) {
    s.state = RunState::kRunning;
  } else if (s.eval_step >= budget) {
    s.state = RunState::kDone;
  } else if (s.exit_code > 0) {
    s.state = RunState::kFailed;
  } else if (HasCheckpoint(dir)) {
    s.state = RunState::kInterrupted;
  } else {
    s.state = RunState::kBroken;
  }
  return s;
}

}  // namespace brhpo::experiments
