// Aligned text and Markdown tables.
#include "core/util/text_table.h"

#include <gtest/gtest.h>

namespace skipframe {
namespace {

TEST(TextTable, PlainColumnsAlignCountingUtf8AsOneColumn) {
  const std::string table = format_table({"task", "100k"}, {{"cartpole-swingup", "5.0 ± 1.0 (3)"}, {"hop", "10.0 ± 2.5 (2/3)"}},
                                         {ColumnAlign::Left, ColumnAlign::Right}, TableStyle::Plain);
  EXPECT_EQ(table,
            "task                          100k\n"
            "----------------  ----------------\n"
            "cartpole-swingup     5.0 ± 1.0 (3)\n"
            "hop               10.0 ± 2.5 (2/3)\n");
}

TEST(TextTable, MarkdownHasAlignmentRulesAndEscapesPipes) {
  const std::string table =
      format_table({"a", "n"}, {{"x|y", "1"}}, {ColumnAlign::Left, ColumnAlign::Right}, TableStyle::Markdown);
  EXPECT_EQ(table,
            "| a    |   n |\n"
            "| :--- | --: |\n"
            "| x\\|y |   1 |\n");
}

TEST(TextTable, DisplayWidthCountsCodePoints) {
  EXPECT_EQ(display_width("±"), 1u);
  EXPECT_EQ(display_width("a ± b"), 5u);
  EXPECT_EQ(display_width(""), 0u);
}

}  // namespace
}  // namespace skipframe
