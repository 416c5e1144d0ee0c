// bench's spreads: a figure whose repetitions range over more than 10% of its median is noisy,
// and the report lists every noisy figure by its JSON pointer.

#include <covariant/bench/harness.h>

#include <gtest/gtest.h>

namespace covariant {
namespace {

TEST(BenchHarness, SpreadOverTenPercentOfTheMedianIsNoisy) {
  EXPECT_FALSE(isNoisy(summarize({10.0, 10.4, 10.9})));  // 0.9 of 10.4
  EXPECT_TRUE(isNoisy(summarize({10.0, 10.4, 11.5})));   // 1.5 of 10.4
  EXPECT_FALSE(toJson(summarize({1.0, 1.0, 1.0})).at("noisy").get<bool>());
  EXPECT_FALSE(toJson(summarize({-0.01, 0.0, 0.02}), false).contains("noisy"))
      << "a difference near 0 has no relative spread";
}

TEST(BenchHarness, NoisyFiguresAreNamedByPointerInReportOrder) {
  nlohmann::ordered_json report;
  report["b"] = {{"spread", toJson(summarize({1.0, 2.0, 3.0}))}};
  report["a"] = nlohmann::ordered_json::array(
      {{{"spread", toJson(summarize({5.0, 5.0, 5.1}))}},
       {{"spread", {{"build_seconds", toJson(summarize({1.0, 1.5, 1.0}))}}}}});
  EXPECT_EQ(noisyFigures(report),
            (std::vector<std::string>{"/b/spread", "/a/1/spread/build_seconds"}));
}

}  // namespace
}  // namespace covariant
