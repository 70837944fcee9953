// core/progress: plain throttled lines with counts, rate and ETA when not on a terminal.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "core/progress.h"

namespace {

std::string read_all(std::FILE* f) {
  std::rewind(f);
  std::string s;
  char buf[512];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, n);
  return s;
}

TEST(Progress, PlainLinesShowCountAndFinish) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    voxgrasp::Progress p("datagen", 10, f);
    p.set_interactive(false);
    p.set_line_interval_seconds(0.0);
    p.advance(3);
    p.update(5, "loss 0.5");
    p.finish("done");
  }
  std::string out = read_all(f);
  std::fclose(f);
  EXPECT_NE(out.find("datagen 3/10 (30%)"), std::string::npos) << out;
  EXPECT_NE(out.find("5/10 (50%)"), std::string::npos) << out;
  EXPECT_NE(out.find("loss 0.5"), std::string::npos) << out;
  EXPECT_NE(out.find("done"), std::string::npos) << out;
  EXPECT_EQ(out.find('\r'), std::string::npos) << "plain output must not redraw";
}

TEST(Progress, ThrottlesPlainLines) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    voxgrasp::Progress p("work", 1000, f);
    p.set_interactive(false);
    p.set_line_interval_seconds(3600.0);
    for (int i = 0; i < 1000; ++i) p.advance();
  }
  std::string out = read_all(f);
  std::fclose(f);
  int lines = 0;
  for (char c : out) lines += c == '\n';
  EXPECT_LE(lines, 1) << out;
}

TEST(Progress, FormatDuration) {
  EXPECT_EQ(voxgrasp::format_duration(12.34), "12.3s");
  EXPECT_EQ(voxgrasp::format_duration(187), "3m07s");
  EXPECT_EQ(voxgrasp::format_duration(3720), "1h02m");
}

}  // namespace
