#include "common/progress.h"

#include <unistd.h>

#include <algorithm>
#include <utility>

#include "common/clock.h"

namespace brhpo {

ProgressLine::ProgressLine(std::FILE* out, std::string plain_prefix)
    : ProgressLine(out, std::move(plain_prefix), isatty(fileno(out)) != 0) {}

ProgressLine::ProgressLine(std::FILE* out, std::string plain_prefix, bool rewrite)
    : out_(out), rewrite_(rewrite), prefix_(std::move(plain_prefix)) {}

void ProgressLine::Show(const std::string& text) {
  if (rewrite_) {
    const int pad = static_cast<int>(open_length_ > text.size() ? open_length_ - text.size() : 0);
    std::fprintf(out_, "\r%s%*s", text.c_str(), pad, "");
    open_length_ = std::max(open_length_, text.size());
    open_ = true;
  } else {
    std::fprintf(out_, "%s%s\n", prefix_.c_str(), text.c_str());
  }
  std::fflush(out_);
}

void ProgressLine::Break() {
  if (!open_) return;
  std::fputc('\n', out_);
  std::fflush(out_);
  open_ = false;
  open_length_ = 0;
}

ProgressCounter::ProgressCounter(std::string label, std::string unit, ProgressLine line,
                                 std::function<double()> clock)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      line_(std::move(line)),
      clock_(clock ? std::move(clock) : std::function<double()>(SteadySeconds)),
      start_(clock_()) {}

void ProgressCounter::operator()(int done, int total) {
  const double now = clock_();
  const int decile = total > 0 ? 10 * done / total : 10;
  const bool last = done == total;
  if (line_.rewrite() ? (now - shown_ < 0.25 && !last) : (decile == decile_ && !last)) return;
  shown_ = now;
  decile_ = decile;
  const double rate = done / std::max(now - start_, 1e-9);
  char text[256];
  std::snprintf(text, sizeof(text), "%s: %s %d/%d (%.0f %ss/s)", label_.c_str(), unit_.c_str(),
                done, total, rate, unit_.c_str());
  line_.Show(text);
  if (last) line_.Break();
}

}  // namespace brhpo
