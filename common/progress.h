// Progress of long work, shown on a stream (stderr): one line rewritten in place on a terminal,
// plain lines elsewhere (a log file, a pipe), so that a log holds a readable history and a
// terminal is not flooded. `brhpo train`'s status line, the evaluation steps and video frames
// of `brhpo render` all go through ProgressLine; ProgressCounter is the "label: unit done/total
// (rate)" form of the last two.
#pragma once

#include <cstdio>
#include <functional>
#include <string>

namespace brhpo {

class ProgressLine {
 public:
  // On `out`, rewritten in place when `out` is a terminal. plain_prefix starts every plain
  // line (never a rewritten one): a tag for logs that mix several sources, e.g. "[train] ".
  explicit ProgressLine(std::FILE* out = stderr, std::string plain_prefix = "");
  // The same with the choice made by the caller (tests; a terminal that is not `out`). The
  // flag comes last so that ProgressLine(out, "[tag] ") cannot mean a bool.
  ProgressLine(std::FILE* out, std::string plain_prefix, bool rewrite);

  bool rewrite() const { return rewrite_; }
  // Rewriting: "\r" + text, padded with spaces over the rest of the previous text, the line
  // left open. Otherwise: plain_prefix + text + "\n". Flushed either way.
  void Show(const std::string& text);
  // Ends an open rewritten line with "\n" (before other output goes to the terminal, and at
  // the end); does nothing when no line is open.
  void Break();

 private:
  std::FILE* out_;
  bool rewrite_;
  std::string prefix_;
  size_t open_length_ = 0;  // length of the open rewritten line
  bool open_ = false;
};

// "label: unit done/total (rate units/s)", e.g. "render: frame 21/21 (140 frames/s)", for work
// counted in units: rewritten at most every 0.25 s on a terminal; as plain lines, one each time
// done crosses a tenth of total. The count done == total is always shown and ends the line.
// The rate is done over the seconds since construction.
class ProgressCounter {
 public:
  // clock: seconds from any fixed origin (default: std::chrono::steady_clock).
  ProgressCounter(std::string label, std::string unit, ProgressLine line = ProgressLine(),
                  std::function<double()> clock = nullptr);
  void operator()(int done, int total);
  // Ends a rewritten line left open by counting stopped short of total (an episode that ended
  // before its step limit).
  void Finish() { line_.Break(); }

 private:
  std::string label_;
  std::string unit_;
  ProgressLine line_;
  std::function<double()> clock_;
  double start_ = 0;
  double shown_ = -1e9;
  int decile_ = -1;
};

}  // namespace brhpo
