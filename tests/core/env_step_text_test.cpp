// Env-step counts on the command line (--at, --max-env-steps) and in table headers.
#include "core/util/env_step_text.h"

#include <gtest/gtest.h>

#include "core/util/errors.h"

namespace skipframe {
namespace {

TEST(EnvStepText, ParsesPlainSuffixedAndExponentForms) {
  EXPECT_EQ(parse_env_step("100000", "--at"), 100000);
  EXPECT_EQ(parse_env_step("100k", "--at"), 100000);
  EXPECT_EQ(parse_env_step("1M", "--at"), 1000000);
  EXPECT_EQ(parse_env_step("2.5k", "--at"), 2500);
  EXPECT_EQ(parse_env_step("5e5", "--at"), 500000);
  EXPECT_EQ(parse_env_step("0", "--at"), 0);
}

TEST(EnvStepText, RefusesWhatIsNotAWholeNonNegativeCount) {
  for (const char* bad : {"", "abc", "-5", "1.5", "10kk", "k", "1e99", "nan", "inf", " 5"}) {
    try {
      parse_env_step(bad, "--at");
      ADD_FAILURE() << bad;
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("--at"), std::string::npos) << bad;
      EXPECT_NE(std::string(e.what()).find("100k"), std::string::npos) << bad;  // says what is allowed
    }
  }
}

TEST(EnvStepText, ListsAreCommaSeparatedWithDuplicatesDropped) {
  EXPECT_EQ(parse_env_step_list("100000,500k", "--at"), (std::vector<std::int64_t>{100000, 500000}));
  EXPECT_EQ(parse_env_step_list("500k, 100k,500000", "--at"), (std::vector<std::int64_t>{500000, 100000}));
  EXPECT_THROW(parse_env_step_list("", "--at"), UsageError);
  EXPECT_THROW(parse_env_step_list("100k,", "--at"), UsageError);
  EXPECT_THROW(parse_env_step_list("100k,,5", "--at"), UsageError);
}

TEST(EnvStepText, FormatsShortHeaders) {
  EXPECT_EQ(format_env_step(100000), "100k");
  EXPECT_EQ(format_env_step(1000000), "1M");
  EXPECT_EQ(format_env_step(1500000), "1500k");
  EXPECT_EQ(format_env_step(12345), "12345");
  EXPECT_EQ(format_env_step(0), "0");
}

}  // namespace
}  // namespace skipframe
