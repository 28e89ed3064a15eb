#include "omninav/mapping/occupancy.h"

#include <gtest/gtest.h>

#include <map>
#include <utility>

#include "mapping/ray_casting.h"

namespace omninav::mapping {
namespace {

MappingOptions Paper() { return MappingOptions{}; }

TEST(BayesUpdaterTest, StereoEventsFollowEquationsOneAndTwo) {
  const MappingOptions o = Paper();
  const BayesUpdater stereo(o.stereo, o);  // P(O|E) = 0.7, P(O|not E) = 0.3, prior 0.5
  LayerCell cell;
  EXPECT_DOUBLE_EQ(stereo.Probability(cell), 0.5);
  stereo.Occupied(&cell);
  // Eq. (1): 0.7 * 0.5 / (0.7 * 0.5 + 0.3 * 0.5) = 0.7
  EXPECT_NEAR(stereo.Probability(cell), 0.7, 1e-6);
  stereo.Occupied(&cell);
  // 0.7 * 0.7 / (0.7 * 0.7 + 0.3 * 0.3) = 0.49 / 0.58
  EXPECT_NEAR(stereo.Probability(cell), 0.49 / 0.58, 1e-6);
  stereo.Free(&cell);
  // Eq. (2) with P(not O|E) = 0.3, P(not O|not E) = 0.7 undoes one hit.
  EXPECT_NEAR(stereo.Probability(cell), 0.7, 1e-6);
  EXPECT_EQ(cell.count, 3);
  EXPECT_EQ(cell.hits, 2);
}

TEST(BayesUpdaterTest, LrfModelAndClamping) {
  const MappingOptions o = Paper();
  const BayesUpdater lrf(o.lrf, o);  // 0.9 / 0.1
  LayerCell cell;
  lrf.Occupied(&cell);
  EXPECT_NEAR(lrf.Probability(cell), 0.9, 1e-6);
  for (int i = 0; i < 10; ++i) lrf.Occupied(&cell);
  EXPECT_NEAR(lrf.Probability(cell), o.clamp_max, 1e-6);  // 0.98
  LayerCell free;
  for (int i = 0; i < 10; ++i) lrf.Free(&free);
  EXPECT_NEAR(lrf.Probability(free), o.clamp_min, 1e-6);  // 0.02
  // From the clamp a single hit brings it back to 0.02*9 / (0.02*9 + 0.98) = 0.155
  lrf.Occupied(&free);
  EXPECT_NEAR(lrf.Probability(free), 0.18 / 1.16, 1e-5);
}

TEST(BayesUpdaterTest, WeakenedDetectionMovesLess) {
  const MappingOptions o = Paper();
  const BayesUpdater stereo(o.stereo, o);
  LayerCell cell;
  stereo.Occupied(&cell, BayesUpdater::kLevels / 2);  // P(O|E) 0.6, P(O|not E) 0.4
  EXPECT_NEAR(stereo.Probability(cell), 0.6, 1e-6);
  LayerCell seen;
  stereo.Free(&seen, BayesUpdater::kLevels / 2);  // the same model, not-O: 0.4 / (0.4 + 0.6)
  EXPECT_NEAR(stereo.Probability(seen), 0.4, 1e-6);
}

// One observation's events: a cell keeps its strongest event (occupied over free over no
// measurement) and, among events of that kind, the strongest level.
TEST(EventScratchTest, ACellKeepsItsStrongestEventAndLevel) {
  EventScratch s;
  s.Reset({0, 0}, 2);
  s.Mark({0, 0}, kFreeEvent, 3);
  s.Mark({0, 0}, kFreeEvent, 9);
  s.Mark({0, 0}, kNoMeasurement);
  s.Mark({1, 0}, kFreeEvent);
  s.Mark({1, 0}, kOccupiedEvent, 2);
  s.Mark({2, 0}, kOccupiedEvent, 5);
  s.Mark({2, 0}, kOccupiedEvent, 4);
  s.Mark({0, 1}, kNoMeasurement);
  s.Mark({9, 9}, kFreeEvent);  // outside the square: dropped
  std::map<std::pair<int, int>, std::pair<Event, int>> got;
  s.ForEach([&](const CellIndex& c, Event e, int level) { got[{c.x, c.y}] = {e, level}; });
  ASSERT_EQ(got.size(), 4u);
  EXPECT_EQ(got[std::make_pair(0, 0)], (std::pair<Event, int>(kFreeEvent, 9)));
  EXPECT_EQ(got[std::make_pair(1, 0)], (std::pair<Event, int>(kOccupiedEvent, 2)));
  EXPECT_EQ(got[std::make_pair(2, 0)], (std::pair<Event, int>(kOccupiedEvent, 5)));
  EXPECT_EQ(got[std::make_pair(0, 1)].first, kNoMeasurement);
}

TEST(BayesUpdaterTest, ClassifiesWithThePapersThresholdsAndCounts) {
  const MappingOptions o = Paper();
  const BayesUpdater stereo(o.stereo, o);
  LayerCell cell;
  EXPECT_EQ(stereo.Classify(cell), CellClass::kUndecidedWithoutObservation);
  stereo.Occupied(&cell);  // exactly 0.7: not "larger than 0.7"
  EXPECT_EQ(stereo.Classify(cell), CellClass::kUndecidedWithoutObservation);
  stereo.Occupied(&cell);  // 0.845
  EXPECT_EQ(stereo.Classify(cell), CellClass::kObstacle);
  LayerCell f;
  stereo.Free(&f);  // 0.3: undecided
  EXPECT_EQ(stereo.Classify(f), CellClass::kUndecidedWithoutObservation);
  stereo.Free(&f);  // 0.155 < 0.2
  EXPECT_EQ(stereo.Classify(f), CellClass::kFree);
  LayerCell dark;  // a textureless object: only "no measurement" counts
  for (int i = 0; i < 5; ++i) stereo.NoMeasurement(&dark);
  EXPECT_EQ(stereo.Classify(dark), CellClass::kUndecidedWithoutObservation);  // 5 is not > 5
  stereo.NoMeasurement(&dark);
  EXPECT_EQ(stereo.Classify(dark), CellClass::kUndecidedWithObservation);
  EXPECT_DOUBLE_EQ(stereo.Probability(dark), 0.5);
  const BayesUpdater lrf(o.lrf, o);
  LayerCell once;
  lrf.NoMeasurement(&once);
  EXPECT_EQ(lrf.Classify(once), CellClass::kUndecidedWithoutObservation);  // 1 is not > 1
  lrf.NoMeasurement(&once);
  EXPECT_EQ(lrf.Classify(once), CellClass::kUndecidedWithObservation);
}

TEST(FusionTest, TheLogicalRulesOfSectionTwoB2) {
  using C = CellClass;
  const C all[] = {C::kUndecidedWithoutObservation, C::kUndecidedWithObservation, C::kFree,
                   C::kObstacle};
  int free_count = 0;
  for (C s : all) {
    for (C l : all) {
      const bool expected = (s == C::kFree && l == C::kFree) ||
                            (s == C::kFree && l == C::kUndecidedWithObservation) ||
                            (l == C::kFree && s == C::kUndecidedWithObservation);
      EXPECT_EQ(FusedFree(s, l), expected) << CellClassName(s) << " / " << CellClassName(l);
      free_count += FusedFree(s, l);
    }
  }
  EXPECT_EQ(free_count, 3);
  EXPECT_TRUE(FusedFree(C::kObstacle, C::kFree, /*stereo_present=*/false));
  EXPECT_FALSE(FusedFree(C::kFree, C::kUndecidedWithObservation, false));
}

TEST(HeightStatsTest, ViewsAddAndLeaveExactly) {
  // Levels of 5 cm from z0 = 0.075: views at 0.675 (level 12, twice), 0.725 (13), 0.775 (14).
  HeightStats h;
  h.Change(+1, 12, 2, 1);
  h.Change(+1, 13, 1, 0);
  h.Change(+1, 14, 1, 1);
  h.Derive(true, 0.075, 0.05);
  EXPECT_EQ(h.n, 4);
  EXPECT_EQ(h.at_plane_n, 2);
  EXPECT_NEAR(h.mean_m, 0.7125, 1e-6);
  EXPECT_NEAR(h.variance(), 0.0025 * 11.0 / 12.0, 1e-7);  // sample variance of the four views
  // A column without an occupied voxel has no statistics; its views come back with one.
  h.Derive(false, 0.075, 0.05);
  EXPECT_EQ(h.n, 0);
  EXPECT_EQ(h.sigma(), 0.0);
  // Views taken out leave the rest as if they had never come.
  h.Change(-1, 14, 1, 1);
  h.Derive(true, 0.075, 0.05);
  EXPECT_EQ(h.n, 3);
  EXPECT_EQ(h.at_plane_n, 1);
  EXPECT_NEAR(h.mean_m, 0.075 + 0.05 * 37.0 / 3.0, 1e-6);
  EXPECT_NEAR(h.variance(), 0.0025 / 3.0, 1e-7);
}

}  // namespace
}  // namespace omninav::mapping
