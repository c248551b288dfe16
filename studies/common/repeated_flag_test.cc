// All of a repeated flag's values, in every form absl parses, and nothing of other flags whose
// names merely start alike or of arguments after "--".
#include "studies/common/repeated_flag.h"

#include <string>
#include <vector>

#include "gtest/gtest.h"

namespace granular {
namespace {

using Values = std::vector<std::string>;

Values ValuesOf(std::vector<const char*> argv) {
  return AllFlagValues(static_cast<int>(argv.size()), argv.data(), "set");
}

TEST(RepeatedFlagTest, EveryFormInOrder) {
  EXPECT_EQ(ValuesOf({"study", "--set=seed=2", "--threads=1", "-set=a=1,b=2", "--set", "c=3",
                      "-set", "d=4"}),
            (Values{"seed=2", "a=1,b=2", "c=3", "d=4"}));
}

TEST(RepeatedFlagTest, OtherFlagsAndPositionalsAreNotTaken) {
  EXPECT_EQ(ValuesOf({"study", "--settle=1", "--setx", "y", "--config=--set=z", "set=w"}),
            Values{});
  // The value of a flag in the two-argument form is not read as a flag of its own.
  EXPECT_EQ(ValuesOf({"study", "--set", "--set=x"}), Values{"--set=x"});
  EXPECT_EQ(ValuesOf({"study", "--set=a=1", "--", "--set=b=2"}), Values{"a=1"});
  EXPECT_EQ(ValuesOf({"study", "--set"}), Values{});
  EXPECT_EQ(ValuesOf({"study", "--set="}), Values{""});
}

}  // namespace
}  // namespace granular
