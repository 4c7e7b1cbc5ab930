// Core SARFID tests on generated reads (robot geometry, fixed seeds).
#include "monitor_sarfid/sarfid.h"

#include <algorithm>
#include <map>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "monitor_sarfid/synthetic.h"

namespace monitor_sarfid {
namespace {

SyntheticPass RotatingPass() {
  SyntheticPass pass;
  pass.x_start_m = -1.5;
  pass.duration_s = 30.0;
  return pass;
}

SyntheticPass FixedPass() {
  SyntheticPass pass = RotatingPass();
  pass.motion.mode = "fixed";
  return pass;
}

TEST(MatchingFunctionTest, NoiselessReadsGiveNccOneAtTheTagWhateverTheOffsets) {
  SyntheticPass pass = RotatingPass();
  pass.phase_noise_rad = 0.0;
  const Eigen::Vector3d tag(0.1, 0.6, 1.2);
  SolverOptions options;
  for (unsigned seed : {1u, 2u, 3u}) {  // each seed draws other per-(antenna, channel) offsets
    std::mt19937 rng(seed);
    const auto reads = SimulateTagReads(tag, pass, &rng);
    ASSERT_GT(reads.size(), 100u);
    const MatchingFunction f(reads, options);
    EXPECT_GT(f.num_sequences(), 4);
    EXPECT_NEAR(f.Evaluate(tag), 1.0, 1e-6);
    EXPECT_NEAR(f.EvaluateUnweighted(tag), 1.0, 1e-6);
    for (int axis = 0; axis < 3; ++axis) {
      for (double step : {-0.02, 0.02}) {
        Eigen::Vector3d q = tag;
        q[axis] += step;
        EXPECT_LT(f.Evaluate(q), f.Evaluate(tag) - 1e-3) << axis << " " << step;
      }
    }
  }
}

TEST(SolveTagTest, RotatingAntennasLocalizeInThreeDimensions) {
  const SyntheticPass pass = RotatingPass();
  SolverOptions options;
  std::mt19937 rng(7);
  for (const Eigen::Vector3d& tag : {Eigen::Vector3d(0.0, 0.5, 1.0), Eigen::Vector3d(0.2, 0.7, 1.5),
                                     Eigen::Vector3d(-0.1, -0.4, 1.3)}) {
    const auto reads = SimulateTagReads(tag, pass, &rng);
    const TagEstimate est = SolveTag(reads, options);
    EXPECT_NE(est.status, TagStatus::kInsufficient) << est.reason;
    EXPECT_LT((est.p_world - tag).norm(), 0.05) << est.p_world.transpose();
    EXPECT_GT(est.quality, 0.8);
    EXPECT_EQ(est.n_reads, static_cast<int>(reads.size()));
    EXPECT_GT(est.aperture.x(), 0.5);
    EXPECT_GT(est.aperture.z(), 0.3);  // the arms sweep z
    EXPECT_LT(est.sigma.maxCoeff(), 0.05);
    EXPECT_GT(est.sigma.minCoeff(), 0.0);
  }
}

TEST(SolveTagTest, SameSeedSameResultAndOffsetsDoNotMatter) {
  const SyntheticPass pass = RotatingPass();
  const Eigen::Vector3d tag(0.05, 0.55, 1.1);
  std::mt19937 rng(3);
  auto reads = SimulateTagReads(tag, pass, &rng);
  SolverOptions options;
  const TagEstimate a = SolveTag(reads, options);
  const TagEstimate b = SolveTag(reads, options);
  EXPECT_EQ(a.p_world, b.p_world);
  EXPECT_EQ(a.evaluations, b.evaluations);
  // Shifting every phase of one (antenna, channel) sequence changes nothing.
  for (auto& o : reads) {
    if (o.antenna == 1 && o.frequency_hz == pass.channels_hz[0]) {
      o.phase_rad = std::fmod(o.phase_rad + 2.0, 2.0 * M_PI);
    }
  }
  const TagEstimate c = SolveTag(reads, options);
  EXPECT_LT((c.p_world - a.p_world).norm(), 1e-3);
  EXPECT_LT((c.p_world - tag).norm(), 0.05);
}

TEST(SolveTagTest, OutlierReadsAreTolerated) {
  const SyntheticPass pass = RotatingPass();
  const Eigen::Vector3d tag(0.0, 0.6, 1.25);
  std::mt19937 rng(11);
  auto reads = SimulateTagReads(tag, pass, &rng);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * M_PI);
  for (size_t i = 0; i < reads.size(); i += 8) reads[i].phase_rad = phase(rng);  // 12.5 % garbage
  const TagEstimate est = SolveTag(reads, SolverOptions());
  EXPECT_LT((est.p_world - tag).norm(), 0.05) << est.p_world.transpose();
}

TEST(SolveTagTest, FixedSingleAntennaLeavesHeightAmbiguous) {
  SyntheticPass pass = FixedPass();
  pass.ports = {2};  // lower left antenna only, at 0.94 m: a straight line aperture
  const Eigen::Isometry3d T = SyntheticAntennaPose(pass, 2, 0.0);
  const Eigen::Vector3d tag(0.0, T.translation().y() + 0.6, T.translation().z());
  std::mt19937 rng(5);
  const auto reads = SimulateTagReads(tag, pass, &rng);
  const TagEstimate est = SolveTag(reads, SolverOptions());
  ASSERT_NE(est.status, TagStatus::kInsufficient) << est.reason;
  EXPECT_EQ(est.status, TagStatus::kAmbiguous);
  // The estimate lies somewhere on the circle about the aperture line (where, and whether the
  // status says "flat" or "second peak", depends on the search): the long axis of the
  // covariance is along that circle (in the y-z plane) and 0.1 m or more, and z, which the
  // circle mixes with y, is left undetermined (a resolved z has sigma ~1 mm).
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(est.covariance);
  EXPECT_GT(std::sqrt(eig.eigenvalues()[2]), 0.1) << est.reason;
  EXPECT_LT(std::abs(eig.eigenvectors().col(2).x()), 0.2);
  EXPECT_GT(est.sigma.z(), 0.05) << est.reason << " at " << est.p_world.transpose() << ", sigma "
                                 << est.sigma.transpose();
  EXPECT_LT(est.sigma.x(), 0.05);
  // Range from the aperture line is still right.
  const Eigen::Vector3d rel = est.p_world - T.translation();
  EXPECT_NEAR(std::hypot(rel.y(), rel.z()), 0.6, 0.05);
  EXPECT_NEAR(est.p_world.x(), tag.x(), 0.05);
}

// Competing peaks decided by the weaker reads (resolve_window_db). The strong reads come from one
// fixed antenna, a straight aperture along x: in the search plane y = y_tag the tag is at one of
// two points mirrored about the antenna's height, which score the same. The reads of the other
// antenna on that side (0.51 m higher), 20 dB weaker (outside rssi_window_db, inside
// resolve_window_db), tell them apart.
TEST(SolveTagTest, WeakerReadsDecideBetweenMirroredPeaks) {
  SyntheticPass pass = FixedPass();
  pass.ports = {1, 2};
  const Eigen::Isometry3d T = SyntheticAntennaPose(pass, 2, 0.0);
  const Eigen::Vector3d tag(0.0, T.translation().y() + 0.6, T.translation().z() + 0.2);
  const Eigen::Vector3d mirror(tag.x(), tag.y(), T.translation().z() - 0.2);
  std::mt19937 rng(5);
  std::vector<Observation> reads = SimulateTagReads(tag, pass, &rng);
  int weak = 0;
  for (Observation& o : reads) {
    o.rssi_dbm = o.antenna == 2 ? -50.0 : -70.0;
    weak += o.antenna != 2;
  }
  ASSERT_GT(weak, 20);
  Box plane;
  plane.min = Eigen::Vector3d(-0.5, tag.y(), T.translation().z() - 0.5);
  plane.max = Eigen::Vector3d(0.5, tag.y(), T.translation().z() + 0.5);
  SolverOptions off;
  off.resolve_window_db = 0.0;
  const TagEstimate without = SolveTag(reads, off, plane);
  // Without the weaker reads: one of the two (the mirror, with these seeds).
  EXPECT_LT((without.p_world - mirror).norm(), 0.03) << without.p_world.transpose();
  const TagEstimate with = SolveTag(reads, SolverOptions(), plane);
  EXPECT_LT((with.p_world - tag).norm(), 0.03) << with.p_world.transpose();
  EXPECT_EQ(with.status, TagStatus::kOk) << with.reason;
}

// The near pass of RotatingPass plus `n_parked` reads of the robot parked at x_parked_m (its arms
// turning, reading up to max_range_m) 13.5 dB below the pass, inside the RSSI window (15 dB) and
// outside the strong reads' (10 dB): the live round's parked reads (docs/sarfid.md, step 5).
std::vector<Observation> PassAndParkedReads(const Eigen::Vector3d& tag, double x_parked_m,
                                            double max_range_m, int n_parked) {
  std::mt19937 rng(11);
  std::vector<Observation> reads = SimulateTagReads(tag, RotatingPass(), &rng);
  EXPECT_GT(reads.size(), 150u);
  SyntheticPass parked = RotatingPass();
  parked.speed_m_s = 0.0;
  parked.x_start_m = x_parked_m;
  parked.duration_s = 60.0;
  parked.max_range_m = max_range_m;
  parked.beam_half_angle_deg = 90.0;
  parked.reads_per_tag = n_parked;
  std::mt19937 same_offsets(11);  // the same per-(antenna, channel) phase offsets as the pass
  std::vector<Observation> far = SimulateTagReads(tag, parked, &same_offsets);
  EXPECT_GT(far.size(), 0.75 * n_parked);
  const double reference = RssiReference(reads);
  for (Observation& o : far) {
    o.t_s += 100.0;
    o.rssi_dbm = reference - 13.5;
    EXPECT_GT((o.p_world_antenna - tag).norm(), SolverOptions().max_range_m);
    reads.push_back(o);
  }
  const double all_reference = RssiReference(reads);
  EXPECT_GT(far.front().rssi_dbm, all_reference - SolverOptions().rssi_window_db);
  EXPECT_LT(far.front().rssi_dbm, all_reference - SolverOptions().feasible_window_db);
  return reads;
}

// The live round's failure: the robot parked 3.4 m from a tag (beyond max_range_m) reads it for a
// minute. Those reads are half of the samples, so the tag's place is out of range of more than
// 1 - feasible_fraction of them: infeasible, and the search returns a compromise with a low NCC.
// The retry over the feasible volume of the strong reads finds the tag.
TEST(SolveTagTest, FarParkedReadsDoNotMakeTheTagInfeasible) {
  const Eigen::Vector3d tag(0.0, 0.6, 1.2);
  const std::vector<Observation> reads = PassAndParkedReads(tag, -3.4, 5.0, 200);
  // The search alone (the balanced-aperture passes, started from its estimate, can walk back to
  // the tag: not what is tested here).
  SolverOptions search;
  search.balanced_aperture.enabled = false;
  SolverOptions no_retry = search;
  no_retry.retry_below_quality = 0.0;
  const TagEstimate pulled = SolveTag(reads, no_retry);
  EXPECT_GT((pulled.p_world - tag).norm(), 0.10) << pulled.p_world.transpose();
  EXPECT_LT(pulled.quality, SolverOptions().retry_below_quality);
  for (const SolverOptions& options : {search, SolverOptions()}) {
    const TagEstimate est = SolveTag(reads, options);
    EXPECT_LT((est.p_world - tag).norm(), 0.03) << est.p_world.transpose();
    EXPECT_GT(est.quality, 0.8);
    EXPECT_EQ(est.status, TagStatus::kOk) << est.reason;
  }
}

// The same parked reads further away (7 m), more of them: no cell is in range of
// feasible_fraction of the samples, and the search over every read finds nothing. A tag read 500
// times must not end insufficient: the feasible volume of the strong reads is searched (the live
// round's tag E2801C...16, docs/sarfid.md).
TEST(SolveTagTest, NoFeasibleCellIsSearchedAgainOnTheStrongReads) {
  const Eigen::Vector3d tag(0.0, 0.6, 1.2);
  const std::vector<Observation> reads = PassAndParkedReads(tag, -7.0, 8.5, 300);
  SolverOptions no_retry;
  no_retry.retry_below_quality = 0.0;
  const TagEstimate nothing = SolveTag(reads, no_retry);
  EXPECT_EQ(nothing.status, TagStatus::kInsufficient);
  EXPECT_EQ(nothing.reason, "no feasible cell");
  const TagEstimate est = SolveTag(reads, SolverOptions());
  EXPECT_EQ(est.status, TagStatus::kOk) << est.reason;
  EXPECT_LT((est.p_world - tag).norm(), 0.03) << est.p_world.transpose();
  EXPECT_GT(est.quality, 0.8);
  EXPECT_EQ(est.n_reads, static_cast<int>(reads.size()));
}

// A re-solve's start point (SolveTag's start: the balanced-aperture passes give their previous
// estimate) is kept at every level, whatever the coarse grid ranks it. A coarse grid that cannot
// rank (6 coarse samples) with one kept cell and one swarm ends 20 cm off on a lobe; from the
// start point 2.4 cm off the tag, the search ends on the tag (the live round's tag E2801C02...14:
// a pass keeps 32 cells, and its coarse function ranked the peak's cell below them).
TEST(SolveTagTest, TheStartPointIsKeptWhenTheCoarseGridMissesThePeak) {
  const Eigen::Vector3d tag(0.05, 0.65, 1.2);
  std::mt19937 rng(1);
  const std::vector<Observation> reads = SimulateTagReads(tag, RotatingPass(), &rng);
  SolverOptions options;
  options.balanced_aperture.enabled = false;
  options.retry_below_quality = 0.0;
  options.coarse_max_samples = 6;
  options.level_keep = 1;
  options.pso_seeds = 1;
  const Eigen::Vector3d start = tag + Eigen::Vector3d(0.01, -0.02, 0.01);
  Box box;
  box.min = start - Eigen::Vector3d::Constant(0.25);
  box.max = start + Eigen::Vector3d::Constant(0.25);
  const TagEstimate lost = SolveTag(reads, options, box);
  EXPECT_GT((lost.p_world - tag).norm(), 0.10) << lost.p_world.transpose();
  const TagEstimate est = SolveTag(reads, options, box, start);
  EXPECT_LT((est.p_world - tag).norm(), 0.01) << est.p_world.transpose();
  EXPECT_GT(est.quality, lost.quality);
  // A start outside the box is not used.
  const TagEstimate outside = SolveTag(reads, options, box, Eigen::Vector3d(5.0, 5.0, 5.0));
  EXPECT_EQ(outside.p_world, lost.p_world);
}

// The search's feasible blocks, found chunk by chunk with bounds on the count of positions, are
// exactly those of testing every block: a rotating pass, the pass with parked reads, fixed
// antennas, a beam widened past a half space, a short range, and a box fixed on one axis.
TEST(FeasibleBlocksTest, FeasibleBlocksAreThoseOfTheBlockTest) {
  const Eigen::Vector3d tag(0.0, 0.6, 1.2);
  std::mt19937 rng(5);
  const std::vector<Observation> pass = SimulateTagReads(tag, RotatingPass(), &rng);
  const std::vector<Observation> fixed = SimulateTagReads(tag, FixedPass(), &rng);
  const std::vector<Observation> parked = PassAndParkedReads(tag, -3.4, 5.0, 200);
  SolverOptions wide;
  wide.beam_margin_deg = 60.0;  // 112.5 deg half angle
  SolverOptions short_range;
  short_range.max_range_m = 0.8;
  SolverOptions fine;
  fine.feasibility_step_m = 0.1;
  Box big;
  big.min = Eigen::Vector3d(-4.0, -3.5, -2.0);
  big.max = Eigen::Vector3d(4.0, 4.0, 4.5);
  Box plane = big;
  plane.min.z() = plane.max.z() = 1.2;
  size_t total = 0, cases = 0;
  for (const auto* reads : {&pass, &fixed, &parked}) {
    for (const SolverOptions& options : {SolverOptions(), wide, short_range, fine}) {
      const MatchingFunction f(*reads, options);
      for (const Box& box : {big, plane, FeasibleBox(f, options, std::nullopt)}) {
        const auto chunked = FeasibleBlockCentres(f, options, box);
        const auto each = FeasibleBlockCentres(f, options, box, /*hierarchical=*/false);
        ASSERT_EQ(chunked.size(), each.size()) << "case " << cases;
        for (size_t i = 0; i < each.size(); ++i) ASSERT_EQ(chunked[i], each[i]) << "case " << cases;
        total += each.size();
        ++cases;
      }
    }
  }
  EXPECT_GT(total, 1000u);  // the cases have feasible blocks to compare
}

// A tag passed close by: only 16 reads in the RSSI window (the closest ones), the others 18 dB
// weaker. Fewer than min_window_reads: solved on the reads of the resolve window; the status
// insufficient is still decided on the window (min_reads).
TEST(SolveTagTest, FewReadsInTheWindowAreSolvedOnTheWiderWindow) {
  const Eigen::Vector3d tag(0.0, 0.5, 1.2);
  std::mt19937 rng(13);
  std::vector<Observation> reads = SimulateTagReads(tag, RotatingPass(), &rng);
  ASSERT_GT(reads.size(), 100u);
  for (size_t i = 0; i < reads.size(); ++i) reads[i].rssi_dbm = i % 8 == 0 ? -40.0 : -58.0;
  const int strong = static_cast<int>((reads.size() + 7) / 8);
  ASSERT_LT(strong, SolverOptions().min_window_reads);
  ASSERT_GE(strong, SolverOptions().min_reads);
  SolverOptions narrow;
  narrow.min_window_reads = 0;
  const TagEstimate only_strong = SolveTag(reads, narrow);
  EXPECT_EQ(only_strong.n_reads, strong);
  const TagEstimate est = SolveTag(reads, SolverOptions());
  EXPECT_EQ(est.n_reads, static_cast<int>(reads.size()));
  EXPECT_LT((est.p_world - tag).norm(), 0.03) << est.p_world.transpose();
  EXPECT_EQ(est.status, TagStatus::kOk) << est.reason;
  // Too few reads in the window for min_reads: insufficient, however many weaker reads there are.
  SolverOptions strict;
  strict.min_reads = strong + 1;
  EXPECT_EQ(SolveTag(reads, strict).status, TagStatus::kInsufficient);
}

// 16 reads in 8 (antenna, channel) sequences: each sequence's unknown phase offset leaves 8 phase
// differences for 3 coordinates (setup A's tags 10-270 cm off, docs/sarfid.md): insufficient. Three
// reads per sequence (16 differences): solved.
TEST(SolveTagTest, TooFewPhaseDifferencesAreInsufficient) {
  const Eigen::Vector3d tag(0.0, 0.5, 1.2);
  std::mt19937 rng(17);
  const std::vector<Observation> reads = SimulateTagReads(tag, RotatingPass(), &rng);
  auto per_sequence = [&](int k) {
    std::map<std::pair<int, double>, int> count;
    std::vector<Observation> out;
    for (size_t i = 0; i < reads.size(); i += 3) {  // spread along the pass
      const Observation& o = reads[i];
      if (count[{o.antenna, o.frequency_hz}]++ < k) out.push_back(o);
    }
    return out;
  };
  const std::vector<Observation> two = per_sequence(2), three = per_sequence(3);
  ASSERT_GE(two.size(), 12u);  // enough reads for min_reads: the differences decide
  const TagEstimate few = SolveTag(two, SolverOptions());
  EXPECT_EQ(few.status, TagStatus::kInsufficient);
  EXPECT_NE(few.reason.find("phase differences"), std::string::npos) << few.reason;
  const TagEstimate enough = SolveTag(three, SolverOptions());
  EXPECT_NE(enough.status, TagStatus::kInsufficient) << enough.reason;
}

// The paper's single tag (Fig. 9/11) at (-1.24, -0.88, 1.35) m on the robot's right. Arms fixed:
// every antenna moves on a straight line along x, so one antenna height leaves the tag anywhere on
// a circle about that line (z coupled with y); two heights 0.51 m apart cross two such circles at
// a shallow angle. Arms rotating: each antenna sweeps 0.5 m of height, z is resolved.
TEST(SolveTagTest, PaperTagHeightIsAmbiguousWithFixedArmsAndResolvedWithRotatingArms) {
  const Eigen::Vector3d tag(-1.24, -0.88, 1.35);
  SolverOptions options;
  options.max_range_m = 1.5;
  auto solve = [&](const std::string& mode, const std::vector<int>& ports) {
    SyntheticPass pass;
    pass.x_start_m = -3.0;
    pass.duration_s = 60.0;
    pass.max_range_m = 1.5;
    pass.motion.mode = mode;
    pass.ports = ports;
    std::mt19937 rng(7);
    return SolveTag(SimulateTagReads(tag, pass, &rng), options);
  };
  // Only the upper right antenna (#3, 1.45 m with the arms fixed): z is not determined.
  const TagEstimate fixed_one = solve("fixed", {3});
  ASSERT_NE(fixed_one.status, TagStatus::kInsufficient) << fixed_one.reason;
  EXPECT_EQ(fixed_one.status, TagStatus::kAmbiguous);
  EXPECT_GT(fixed_one.sigma.z(), 0.15);
  EXPECT_NEAR(fixed_one.p_world.x(), tag.x(), 0.03);
  // The same antenna on its rotating arm: z within a few cm.
  const TagEstimate rotating_one = solve("rotating", {3});
  EXPECT_EQ(rotating_one.status, TagStatus::kOk) << rotating_one.reason;
  EXPECT_LT(std::abs(rotating_one.p_world.z() - tag.z()), 0.03);
  EXPECT_LT(rotating_one.sigma.z(), 0.03);
  // Both right antennas (#3 at 1.45 m, #4 at 0.94 m): fixed arms resolve z, but several times
  // less well than rotating arms.
  const TagEstimate fixed_two = solve("fixed", {3, 4});
  const TagEstimate rotating_two = solve("rotating", {3, 4});
  EXPECT_LT((rotating_two.p_world - tag).norm(), 0.03);
  EXPECT_GT(fixed_two.sigma.z(), 3.0 * rotating_two.sigma.z());
}

TEST(SolveTagTest, VolumeWithEqualBoundsFixesTheCoordinate) {
  const SyntheticPass pass = RotatingPass();
  const Eigen::Vector3d tag(0.0, 0.6, 1.2);
  std::mt19937 rng(9);
  const auto reads = SimulateTagReads(tag, pass, &rng);
  Box volume;
  volume.min = Eigen::Vector3d(-2.0, 0.0, 1.2);
  volume.max = Eigen::Vector3d(2.0, 2.0, 1.2);
  const TagEstimate est = SolveTag(reads, SolverOptions(), volume);
  EXPECT_EQ(est.p_world.z(), 1.2);
  EXPECT_EQ(est.sigma.z(), 0.0);
  EXPECT_LT((est.p_world - tag).norm(), 0.05);
}

TEST(SolveTagTest, TooFewReadsOrTooSmallApertureIsInsufficient) {
  const SyntheticPass pass = RotatingPass();
  std::mt19937 rng(2);
  auto reads = SimulateTagReads(Eigen::Vector3d(0.0, 0.6, 1.2), pass, &rng);
  const std::vector<Observation> few(reads.begin(), reads.begin() + 5);
  TagEstimate est = SolveTag(few, SolverOptions());
  EXPECT_EQ(est.status, TagStatus::kInsufficient);
  EXPECT_EQ(est.p_world, Eigen::Vector3d::Zero());
  EXPECT_EQ(est.n_reads, 5);
  for (auto& o : reads) o.p_world_antenna = reads.front().p_world_antenna;  // robot standing still
  est = SolveTag(reads, SolverOptions());
  EXPECT_EQ(est.status, TagStatus::kInsufficient);
  EXPECT_EQ(est.reason, "aperture too small");
  EXPECT_EQ(SolveTag({}, SolverOptions()).status, TagStatus::kInsufficient);
}

TEST(SolveTagTest, HologramBaselineFindsATagInAPlane) {
  // A straight 1 m aperture along x at y = z = 0, tag in the plane z = 0 (the AdaRF layout).
  std::mt19937 rng(4);
  std::normal_distribution<double> noise(0.0, 0.05);
  const Eigen::Vector3d tag(0.5, 0.7, 0.0);
  std::vector<Observation> reads;
  for (int stop = 0; stop < 50; ++stop) {
    for (int ch = 0; ch < 4; ++ch) {
      Observation o;
      o.t_s = stop + 0.1 * ch;
      o.antenna = 1;
      o.frequency_hz = 920.625e6 + 0.5e6 * ch;
      o.p_world_antenna = Eigen::Vector3d(0.02 * (stop + 1), 0.0, 0.0);
      o.boresight_world = Eigen::Vector3d::UnitY();
      const double d = (tag - o.p_world_antenna).norm();
      o.phase_rad = std::fmod(
          4 * M_PI * o.frequency_hz * d / kSpeedOfLight + ch + noise(rng) + 8 * M_PI, 2 * M_PI);
      reads.push_back(o);
    }
  }
  Box volume;
  volume.min = Eigen::Vector3d(-0.2, 0.05, 0.0);
  volume.max = Eigen::Vector3d(1.2, 1.3, 0.0);
  SolverOptions options;
  options.hologram_step_m = 0.002;
  const TagEstimate holo = SolveTagHologram(reads, options, volume);
  EXPECT_LT((holo.p_world - tag).norm(), 0.03) << holo.p_world.transpose();
  const TagEstimate est = SolveTag(reads, options, volume);
  EXPECT_LT((est.p_world - tag).norm(), 0.03) << est.p_world.transpose();
  EXPECT_EQ(est.p_world.z(), 0.0);
}

TEST(OptionsTest, ValidateRejectsBadValues) {
  SolverOptions options;
  EXPECT_EQ(options.Validate(), "");
  options.combine = "sum";
  EXPECT_NE(options.Validate().find("combine"), std::string::npos);
  options = SolverOptions();
  options.max_range_m = 0.0;
  EXPECT_NE(options.Validate().find("max_range_m"), std::string::npos);
}

}  // namespace
}  // namespace monitor_sarfid
