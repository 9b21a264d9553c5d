#include "eval/drive/progress.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace sylva::eval {
namespace {

std::string Captured(std::FILE* f) {
  std::rewind(f);
  std::string s;
  for (int c; (c = std::fgetc(f)) != EOF;) s += static_cast<char>(c);
  return s;
}

TEST(Progress, WritesALinePerTenPercentWhenNotATerminal) {
  std::FILE* f = std::tmpfile();
  Progress p("work", f);
  for (int i = 0; i <= 100; ++i) p.Update(i / 100.0, "x");
  p.Done();
  const std::string out = Captured(f);
  std::fclose(f);
  int lines = 0;
  for (char c : out) lines += c == '\n';
  EXPECT_EQ(lines, 11 + 1);  // 0 %, 10 %, ..., 100 %, and "done"
  EXPECT_NE(out.find("work  50%"), std::string::npos) << out;
  EXPECT_NE(out.find("work done in"), std::string::npos);
}

TEST(Progress, IsSilentWithoutAStream) {
  Progress p("quiet", nullptr);
  p.Update(0.5);
  p.Done();  // nothing to check but that it does not crash on a null stream
  SUCCEED();
}

}  // namespace
}  // namespace sylva::eval
