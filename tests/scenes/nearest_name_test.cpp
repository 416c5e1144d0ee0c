#include <covariant/util/nearest_name.h>

#include <gtest/gtest.h>

namespace covariant {
namespace {

const std::vector<std::string> kCommands = {"render", "info", "validate", "cull", "bench"};

TEST(NearestName, OneEditAwayIsSuggested) {
  EXPECT_EQ(nearestName("rendr", kCommands), "render");
  EXPECT_EQ(nearestName("valdiate", kCommands), "validate");  // a swap of neighbours
  EXPECT_EQ(nearestName("--sp", {"--spp", "--seed", "--stats"}), "--spp");
}

TEST(NearestName, TheOnlyNameATypedPrefixBeginsIsSuggested) {
  EXPECT_EQ(nearestName("--res", {"--resolution", "--seed"}), "--resolution");
  EXPECT_EQ(nearestName("--s", {"--spp", "--seed"}), std::nullopt);  // ambiguous
}

TEST(NearestName, NothingCloseSuggestsNothing) {
  EXPECT_EQ(nearestName("zzzzzz", kCommands), std::nullopt);
  EXPECT_EQ(nearestName("", kCommands), std::nullopt);
  EXPECT_EQ(nearestName("render", kCommands), std::nullopt);  // not a typo
  EXPECT_EQ(nearestName(std::string(10000, 'a'), kCommands), std::nullopt);
}

TEST(NearestName, TheClosestOfSeveralWins) {
  EXPECT_EQ(nearestName("boxx", {"boxes", "box"}), "box");
}

TEST(ListNames, ListsInOrderAndCutsLongLists) {
  EXPECT_EQ(listNames({"box", "ball"}), "box, ball");
  EXPECT_EQ(listNames({}), "");
  EXPECT_EQ(listNames({"a", "b", "c"}, 2), "a, b, ... (3 in all)");
}

}  // namespace
}  // namespace covariant
