#include "monitor_sarfid/tag_solver.h"

#include <algorithm>
#include <atomic>

#include <gtest/gtest.h>

#include "monitor_sarfid/synthetic.h"

namespace monitor_sarfid {
namespace {

struct Stream {
  std::vector<std::pair<std::string, TagRead>> reads;  // time order
};

Stream TwoTags(std::vector<Eigen::Vector3d>* tags) {
  SyntheticPass pass;
  pass.x_start_m = -2.5;
  pass.duration_s = 50.0;
  *tags = {Eigen::Vector3d(-1.0, 0.5, 1.2), Eigen::Vector3d(1.0, -0.6, 1.5)};
  Stream s;
  std::mt19937 rng(1);
  for (size_t i = 0; i < tags->size(); ++i)
    for (const TagRead& r : SimulateTagReads((*tags)[i], pass, &rng))
      s.reads.emplace_back("E2" + std::to_string(i), r);
  std::stable_sort(s.reads.begin(), s.reads.end(),
                   [](const auto& a, const auto& b) { return a.second.t_s < b.second.t_s; });
  return s;
}

TEST(TagSolverTest, SolvesEachBurstThenFinishes) {
  std::vector<Eigen::Vector3d> truth;
  const Stream s = TwoTags(&truth);
  std::atomic<int> callbacks{0};
  TagSolver solver(SarfidOptions(), [&](const TagEstimate&) { ++callbacks; });
  for (const auto& [epc, r] : s.reads) {
    solver.AddRead(epc, r);
    solver.Tick(r.t_s);
  }
  solver.Tick(1e9);  // both bursts over
  solver.Finish();
  const auto results = solver.Results();
  ASSERT_EQ(results.size(), 2u);
  for (size_t i = 0; i < truth.size(); ++i) {
    const TagEstimate& t = results.at("E2" + std::to_string(i));
    EXPECT_EQ(t.status, TagStatus::kOk);
    EXPECT_LT((t.p_world - truth[i]).norm(), 0.04) << i;
  }
  const TagSolver::Stats stats = solver.stats();
  EXPECT_EQ(stats.reads, static_cast<long long>(s.reads.size()));
  EXPECT_EQ(stats.solves, callbacks.load());
  EXPECT_GE(stats.solves, 2);
  EXPECT_EQ(stats.queue_size, 0);
}

TEST(TagSolverTest, FullQueueDropsAreCountedAndRetried) {
  std::vector<Eigen::Vector3d> truth;
  const Stream s = TwoTags(&truth);
  SarfidOptions options;
  options.incremental.max_queue = 1;
  TagSolver solver(options, nullptr);
  // Many tags whose bursts all end at once: more jobs than queue room.
  for (int copy = 0; copy < 6; ++copy)
    for (const auto& [epc, r] : s.reads) solver.AddRead(epc + "0" + std::to_string(copy), r);
  solver.Tick(1e9);
  solver.Finish();
  EXPECT_GT(solver.stats().jobs_dropped, 0);
  EXPECT_EQ(solver.Results().size(), 12u);  // the final pass solves the dropped ones
}

TEST(TagSolverTest, ReSolvesOnlyWhenTheApertureGrows) {
  std::vector<Eigen::Vector3d> truth;
  const Stream s = TwoTags(&truth);
  TagSolver solver(SarfidOptions(), nullptr);
  for (const auto& [epc, r] : s.reads)
    if (epc == "E20") solver.AddRead(epc, r);
  solver.Tick(1e9);
  solver.Finish();
  EXPECT_EQ(solver.stats().solves, 1);
  // The same pass again (same positions): no aperture gain, no new solve at Tick.
  for (const auto& [epc, r] : s.reads)
    if (epc == "E20") {
      TagRead later = r;
      later.t_s += 1e9 + 100;
      solver.AddRead(epc, later);
    }
  solver.Tick(3e9);
  EXPECT_EQ(solver.stats().queue_size + solver.stats().solves, 1);
}

}  // namespace
}  // namespace monitor_sarfid
