// report::Appendf: printf onto the end of a string, however long.
#include "app/report/string_format.h"

#include <gtest/gtest.h>

#include <string>

namespace conchrc::report {
namespace {

TEST(Appendf, AppendsWhatPrintfWouldWrite) {
  std::string out = "a";
  Appendf(&out, "%-4s|%.3f|%d\n", "x", 0.5, -7);
  EXPECT_EQ(out, "ax   |0.500|-7\n");
  Appendf(&out, "%s", "");
  EXPECT_EQ(out, "ax   |0.500|-7\n");
}

TEST(Appendf, LongTextIsNotCut) {
  // the two buffers this replaced cut a line at 511 and 1023 characters
  const std::string name(5000, 'n');
  std::string out;
  Appendf(&out, "<text>%s</text>", name.c_str());
  EXPECT_EQ(out, "<text>" + name + "</text>");
}

}  // namespace
}  // namespace conchrc::report
