// common/progress.h: what a terminal and a log see of a progress line and of a counter, with a
// clock the test sets; common/stop_signal.h: SIGINT/SIGTERM as a request to stop.
#include "common/progress.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "common/stop_signal.h"

namespace brhpo {
namespace {

// A FILE* whose bytes the test reads back.
class Capture {
 public:
  Capture() : file_(open_memstream(&data_, &size_)) {}
  ~Capture() {
    std::fclose(file_);
    std::free(data_);
  }
  std::FILE* file() { return file_; }
  std::string text() {
    std::fflush(file_);
    return std::string(data_, size_);
  }

 private:
  char* data_ = nullptr;
  size_t size_ = 0;
  std::FILE* file_;
};

TEST(ProgressLine, PlainLinesCarryThePrefix) {
  Capture out;
  ProgressLine line(out.file(), "[train] ", /*rewrite=*/false);
  EXPECT_FALSE(line.rewrite());
  line.Show("step 10/100");
  line.Break();  // nothing open: nothing written
  line.Show("step 100/100");
  EXPECT_EQ(out.text(), "[train] step 10/100\n[train] step 100/100\n");
}

TEST(ProgressLine, ATerminalLineIsRewrittenAndPaddedOverTheLongerText) {
  Capture out;
  ProgressLine line(out.file(), "[train] ", /*rewrite=*/true);
  line.Show("step 100");
  line.Show("step 9");  // shorter: spaces cover the rest of the previous text
  line.Break();
  line.Break();  // already ended
  line.Show("done");
  EXPECT_EQ(out.text(), "\rstep 100\rstep 9  \n\rdone");
}

TEST(ProgressLine, ANonTerminalStreamGetsPlainLines) {
  Capture out;  // a memory stream is no terminal
  EXPECT_FALSE(ProgressLine(out.file()).rewrite());
  // The prefix alone (as `brhpo train` passes it) is a prefix, not the choice to rewrite.
  ProgressLine line(out.file(), "[train] ");
  EXPECT_FALSE(line.rewrite());
  line.Show("step 1000/1000");
  EXPECT_EQ(out.text(), "[train] step 1000/1000\n");
}

TEST(ProgressCounter, ALogGetsALineAtEachTenthAndTheLast) {
  Capture out;
  double now = 100.0;
  ProgressCounter count("render", "frame", ProgressLine(out.file(), "", false),
                        [&] { return now; });
  for (int done = 1; done <= 21; ++done) {
    now += 0.1;  // 10 frames/s
    count(done, 21);
  }
  const std::string text = out.text();
  // The first count, then each count that reaches a new tenth of 21 (10 * done / 21 grows at
  // 3, 5, 7, ..., 19) and the last.
  EXPECT_EQ(text.rfind("render: frame 1/21 (10 frames/s)\nrender: frame 3/21 (10 frames/s)\n", 0),
            0u)
      << text;
  EXPECT_NE(text.find("render: frame 21/21 (10 frames/s)\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("frame 2/21"), std::string::npos) << text;
  EXPECT_EQ(text.find("frame 4/21"), std::string::npos) << text;
  int lines = 0;
  for (char c : text) lines += c == '\n';
  EXPECT_EQ(lines, 11) << text;
}

TEST(ProgressCounter, ATerminalIsRewrittenAtMostFourTimesASecondAndEndsOnTheLast) {
  Capture out;
  double now = 0.0;
  ProgressCounter count("evaluate", "step", ProgressLine(out.file(), "", true),
                        [&] { return now; });
  for (int done = 1; done <= 10; ++done) {
    now += 0.1;
    count(done, 20);
  }
  // Shown at 0.1 s, 0.4 s, 0.7 s and 1.0 s (steps 1, 4, 7, 10); the episode ended at step 10 of
  // at most 20, so Finish ends the line.
  const std::string text = out.text();
  EXPECT_EQ(text.find('\n'), std::string::npos) << text;
  EXPECT_NE(text.find("\revaluate: step 1/20 (10 steps/s)"), std::string::npos) << text;
  EXPECT_NE(text.find("\revaluate: step 4/20 (10 steps/s)"), std::string::npos) << text;
  EXPECT_NE(text.find("\revaluate: step 10/20 (10 steps/s)"), std::string::npos) << text;
  EXPECT_EQ(text.find("step 2/20"), std::string::npos) << text;
  count.Finish();
  EXPECT_EQ(out.text().back(), '\n');
  // The last count is shown at once and ends the line.
  Capture out2;
  ProgressCounter done("render", "frame", ProgressLine(out2.file(), "", true), [&] { return now; });
  now += 0.5;
  done(5, 5);
  EXPECT_EQ(out2.text(), "\rrender: frame 5/5 (10 frames/s)\n");
}

TEST(StopOnSignals, TheFirstSignalAsksToStopTheSecondEndsTheProcess) {
  {
    StopOnSignals stop;
    EXPECT_FALSE(stop.flag()->load());
    std::raise(SIGTERM);  // handled: the test goes on
    EXPECT_TRUE(stop.flag()->load());
  }
  // Destroyed: the default action is back (checked without dying: ask for it).
  struct sigaction now {};
  sigaction(SIGTERM, nullptr, &now);
  EXPECT_EQ(now.sa_handler, SIG_DFL);
  sigaction(SIGINT, nullptr, &now);
  EXPECT_EQ(now.sa_handler, SIG_DFL);
  {
    StopOnSignals again;  // a new one starts unset
    EXPECT_FALSE(again.flag()->load());
  }
  // In a child: SIGINT, then SIGTERM, ends it with 128 + SIGTERM.
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    StopOnSignals stop;
    std::raise(SIGINT);
    if (!stop.flag()->load()) _exit(1);
    std::raise(SIGTERM);
    _exit(2);  // not reached
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM);
}

}  // namespace
}  // namespace brhpo
