// Regression tests of `corridor check` on stores that hold nothing to judge
// (issue 17, item 6): a criterion over no values fails.
#include <gtest/gtest.h>

#include <string>

#include "core/common/error.h"
#include "reports/criteria.h"
#include "reports/store_reader.h"

namespace corridor::reports {
namespace {

// A store with no trials (a campaign stopped before its first commit).
Store EmptyStore() {
  Store s;
  s.path = "empty.h5";
  s.trials_planned = 10;
  s.complete = false;
  for (const char* name : {"trial_index", "status", "miss_distance_m"}) {
    NumericColumn c;
    c.name = name;
    s.columns.push_back(c);
  }
  return s;
}

TEST(CheckEmptyStore, EveryStatisticOverNoValuesFails) {
  const Store store = EmptyStore();
  for (const char* criterion : {"{metric: status, statistic: nonzero, at_most: 0}",
                                "{metric: miss_distance_m, statistic: sum, at_most: 1000}",
                                "{metric: status, statistic: count, at_most: 5}",
                                "{metric: miss_distance_m, statistic: max, at_most: 1000}"}) {
    const Criteria c = ParseCriteria(std::string("criteria:\n  - ") + criterion + "\n", "g.yaml");
    const std::vector<CriterionResult> r = EvaluateCriteria(c, store);
    ASSERT_EQ(r.size(), 1u);
    EXPECT_FALSE(r[0].passed) << criterion << ": " << r[0].message;
    EXPECT_NE(r[0].message.find("no values"), std::string::npos) << r[0].message;
  }
}

TEST(CheckEmptyStore, AProbabilityOverNoTrialsIsAnError) {
  const Criteria c = ParseCriteria(
      "criteria:\n  - {constraint: heat_rate, probability_at_least: 0.9}\n", "g.yaml");
  EXPECT_THROW(EvaluateCriteria(c, EmptyStore()), InputError);
}

}  // namespace
}  // namespace corridor::reports
