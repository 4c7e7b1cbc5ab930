#include "monitor_sim/rf_model.h"

#include <cmath>
#include <set>

#include <gtest/gtest.h>

namespace monitor_sim {
namespace {

constexpr double kLambda866_3 = 0.3460607849474778;  // c / 866.3 MHz, by hand

Scenario OneTagScenario(const Eigen::Vector3d& p_tag) {
  Scenario s;
  s.name = "one";
  s.size_x_m = 10.0, s.size_y_m = 10.0, s.height_m = 3.0;
  Tag t;
  t.epc = "E28000000000000000000001";
  t.position_m = p_tag;
  t.dipole_axis = Eigen::Vector3d::UnitZ();
  s.tags.push_back(t);
  s.route.waypoints_m = {{1, 1}, {2, 1}, {2, 2}};
  return s;
}

RfOptions CleanOptions() {
  RfOptions o;
  o.shelf_mount_loss_db = 0.0;
  o.mount_loss_std_db = 0.0;
  o.tag_sensitivity_std_db = 0.0;
  o.phase_noise_rad = 0.0;
  o.rssi_noise_db = 0.0;
  o.doppler_noise_hz = 0.0;
  o.singulation_probability = 1.0;
  o.diffuse_waves = 0;
  return o;
}

// Antenna at `p` with its boresight (+x) along world +y.
Eigen::Isometry3d AntennaLookingNorth(const Eigen::Vector3d& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = p;
  return T;
}

TEST(RfPhysicsTest, WavelengthAndFriis) {
  EXPECT_NEAR(WavelengthM(866.3e6), kLambda866_3, 1e-12);
  EXPECT_NEAR(FriisGainDb(2.0, kLambda866_3), -37.2217494231431, 1e-9);
  // Doubling the distance costs 6.02 dB.
  EXPECT_NEAR(FriisGainDb(1.0, 0.35) - FriisGainDb(2.0, 0.35), 6.0206, 1e-4);
}

TEST(RfPhysicsTest, AntennaPatternHasTheHalfPowerBeamWidth) {
  RfOptions o;
  EXPECT_NEAR(PatternExponent(105.0), 1.3965482929284967, 1e-9);
  EXPECT_NEAR(AntennaGainDb(o, 0.0), 5.5, 1e-12);
  EXPECT_NEAR(AntennaGainDb(o, 52.5 * M_PI / 180.0), 5.5 - 3.0103, 1e-3);
  EXPECT_NEAR(AntennaGainDb(o, -0.0), AntennaGainDb(o, 0.0), 1e-12);
  EXPECT_NEAR(AntennaGainDb(o, 2.0), 5.5 - 20.0, 1e-12);  // back lobe
  EXPECT_GT(AntennaGainDb(o, 0.3), AntennaGainDb(o, 0.6));
}

TEST(RfPhysicsTest, TagDipolePattern) {
  RfOptions o;
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(TagGainDb(o, z, Eigen::Vector3d(0, 3, 0)), 2.15, 1e-12);
  EXPECT_NEAR(TagGainDb(o, z, Eigen::Vector3d(0, 1, 1)), 2.15 + 10 * std::log10(0.5), 1e-9);
  EXPECT_NEAR(TagGainDb(o, z, Eigen::Vector3d(0, 0, -2)), 2.15 - 15.0, 1e-12);  // floor
}

TEST(RfPhysicsTest, PhaseModelAgainstHandValues) {
  // 4 pi * 1 m / 0.34606078 m = 36.312610850 rad = 5 * 2 pi + 4.896684314.
  EXPECT_NEAR(PhaseModel(1.0, kLambda866_3, 0.0), 4.896684314436904, 1e-9);
  EXPECT_NEAR(PhaseModel(1.0, kLambda866_3, 2.0), 4.896684314436904 + 2.0 - 2 * M_PI, 1e-9);
  // Half a wavelength further: one full turn more.
  EXPECT_NEAR(PhaseModel(1.0 + kLambda866_3 / 2, kLambda866_3, 0.0), 4.896684314436904, 1e-9);
  const double step = 2 * M_PI / 4096;
  EXPECT_NEAR(QuantizePhase(10.3 * step), 10 * step, 1e-12);
  EXPECT_NEAR(QuantizePhase(2 * M_PI - 0.1 * step), 0.0, 1e-12);
  EXPECT_NEAR(QuantizePhase(-step), 4095 * step, 1e-12);
  EXPECT_DOUBLE_EQ(QuantizeRssi(-60.26), -60.5);
  EXPECT_DOUBLE_EQ(QuantizeRssi(-60.24), -60.0);
}

TEST(RfLinkTest, DirectPathBudgetAndPhase) {
  const Scenario s = OneTagScenario({5.0, 6.0, 1.0});
  const World world(s);
  const RfOptions o = CleanOptions();
  const ReaderModel reader(world, o, 1);
  const Link link = reader.ComputeLink(0, AntennaLookingNorth({5.0, 5.0, 1.0}), 866.3e6, false);
  EXPECT_NEAR(link.distance_m, 1.0, 1e-12);
  const double friis = 20 * std::log10(kLambda866_3 / (4 * M_PI));
  EXPECT_NEAR(link.tag_power_dbm, 31.5 - 1.5 + 5.5 + 2.15 + friis - 3.0, 1e-9);
  EXPECT_NEAR(link.rx_power_dbm, 31.5 - 3.0 + 2 * (5.5 + 2.15 + friis) - 6.0 - 5.0, 1e-9);
  EXPECT_NEAR(link.channel_phase_rad, 4.896684314436904, 1e-9);
  // Multipath (floor, walls) bends the phase a little, never by much.
  const Link mp = reader.ComputeLink(0, AntennaLookingNorth({5.0, 5.0, 1.0}), 866.3e6, true);
  const double diff = std::remainder(mp.channel_phase_rad - link.channel_phase_rad, 2 * M_PI);
  EXPECT_GT(std::abs(diff), 1e-3);
  EXPECT_LT(std::abs(diff), 1.2);
  EXPECT_NE(mp.tag_power_dbm, link.tag_power_dbm);
}

TEST(RfLinkTest, ClothingAndCouplingLosses) {
  Scenario s = OneTagScenario({5.0, 6.2, 1.0});
  Object rack;
  rack.name = "r";
  rack.kind = ObjectKind::kRack;
  rack.center_m = {5.0, 6.2};
  rack.length_m = 2.0, rack.depth_m = 0.6, rack.height_m = 1.6, rack.rail_height_m = 1.6;
  s.objects.push_back(rack);
  s.tags[0].tag_class = TagClass::kClothing;
  RfOptions o = CleanOptions();
  o.clothing_mount_loss_db = 0.0;
  const World world(s);
  const ReaderModel reader(world, o, 1);
  // The direct ray runs 0.3 m inside the rack (its face is at y = 5.9).
  const Link link = reader.ComputeLink(0, AntennaLookingNorth({5.0, 5.0, 1.0}), 866.3e6, false);
  EXPECT_NEAR(link.tag_loss_db, 0.3 * o.clothing_loss_db_per_m, 1e-9);
}

TEST(RfReaderTest, ChannelHoppingVisitsEveryChannelOncePerCycle) {
  const Scenario s = OneTagScenario({5.0, 6.0, 1.0});
  const World world(s);
  const RfOptions o = CleanOptions();
  const ReaderModel a(world, o, 1), b(world, o, 1);
  for (int cycle = 0; cycle < 5; ++cycle) {
    std::set<int> seen;
    for (int j = 0; j < 4; ++j) {
      const double t0 = (4 * cycle + j) * o.channel_dwell_s;
      const int c = a.ChannelIndexAt(t0 + 0.01);
      EXPECT_EQ(c, a.ChannelIndexAt(t0 + o.channel_dwell_s - 0.01));
      EXPECT_EQ(c, b.ChannelIndexAt(t0 + 0.01));
      seen.insert(c);
    }
    EXPECT_EQ(seen.size(), 4u);
  }
  for (int k = 0; k < 8; ++k) EXPECT_EQ(a.PortOfInterrogation(k), k % 4 + 1);
}

TEST(RfReaderTest, ReadTimingSessionAndTimestamps) {
  const Scenario s = OneTagScenario({5.0, 6.0, 1.0});
  const World world(s);
  const RfOptions o = CleanOptions();
  ReaderModel reader(world, o, 1);
  const AntennaPoseFn pose = [](int, double) { return AntennaLookingNorth({5.0, 5.0, 1.0}); };
  std::vector<RfRead> reads;
  reader.Interrogate(5, pose, &reads);
  ASSERT_EQ(reads.size(), 1u);
  const RfRead& r = reads[0];
  EXPECT_GE(r.t_s, 0.05);
  EXPECT_LT(r.t_s, 0.06);
  EXPECT_EQ(r.port, reader.PortOfInterrogation(5));
  EXPECT_EQ(r.epc, "E28000000000000000000001");
  EXPECT_EQ(r.frequency_hz, o.channels_hz[reader.ChannelIndexAt(0.055)]);
  const int channel = reader.ChannelIndexAt(0.055);
  const Link link = reader.ComputeLink(0, pose(1, 0.0), r.frequency_hz);
  EXPECT_NEAR(
      r.phase_rad,
      QuantizePhase(link.channel_phase_rad + reader.Phi0(r.port, channel) + reader.TagPhase(0)),
      1e-12);
  EXPECT_DOUBLE_EQ(r.rssi_dbm, QuantizeRssi(link.rx_power_dbm));
  EXPECT_EQ(reader.ReaderTimestampUs(10.0), 1010000150u);  // 1000 s offset, 15 ppm
  EXPECT_EQ(r.reader_timestamp_us, reader.ReaderTimestampUs(r.t_s));
  // Session flag: quiet for at least half the persistence time, then read again.
  reads.clear();
  for (int k = 6; k < 6 + static_cast<int>(0.5 * o.session_persistence_s / o.interrogation_s) - 1;
       ++k) {
    reader.Interrogate(k, pose, &reads);
  }
  EXPECT_TRUE(reads.empty());
  reader.Interrogate(1000, pose, &reads);
  EXPECT_EQ(reads.size(), 1u);
}

TEST(RfReaderTest, DopplerOfAnApproachingAntennaIsPositive) {
  const Scenario s = OneTagScenario({5.0, 6.0, 1.0});
  const World world(s);
  ReaderModel reader(world, CleanOptions(), 1);
  const AntennaPoseFn pose = [](int, double t) {
    return AntennaLookingNorth({5.0, 5.0 + 0.5 * t, 1.0});
  };
  std::vector<RfRead> reads;
  reader.Interrogate(0, pose, &reads);
  ASSERT_EQ(reads.size(), 1u);
  EXPECT_NEAR(reads[0].doppler_hz, 2 * 0.5 / WavelengthM(reads[0].frequency_hz), 1e-3);
}

TEST(RfReaderTest, FarOrBackLobeTagsAreNotRead) {
  const Scenario s = OneTagScenario({5.0, 1.0, 1.0});  // 4 m behind the antenna
  const World world(s);
  RfOptions o = CleanOptions();
  o.shelf_mount_loss_db = 10.0;
  o.fade_std_db = 1.0;
  ReaderModel reader(world, o, 1);
  const AntennaPoseFn pose = [](int, double) { return AntennaLookingNorth({5.0, 5.0, 1.0}); };
  std::vector<RfRead> reads;
  for (int k = 0; k < 200; ++k) reader.Interrogate(k, pose, &reads);
  EXPECT_TRUE(reads.empty());
}

// Diffuse multipath: a frozen Rician field around each tag. Floor and walls off, so that the
// direct path and the diffuse waves are the only terms.
RfOptions DiffuseOnly(int waves, double k_db) {
  RfOptions o = CleanOptions();
  o.floor_reflection = 0.0;
  o.wall_reflection = 0.0;
  o.diffuse_waves = waves;
  o.diffuse_k_db = k_db;
  return o;
}

TEST(RfDiffuseTest, OffWithoutWavesAndDeterministic) {
  const Scenario s = OneTagScenario({5.0, 6.0, 1.0});
  const World world(s);
  const ReaderModel none(world, DiffuseOnly(0, 3.0), 1);
  const ReaderModel a(world, DiffuseOnly(8, 3.0), 1), b(world, DiffuseOnly(8, 3.0), 1);
  const ReaderModel c(world, DiffuseOnly(8, 3.0), 2);
  const Eigen::Isometry3d T = AntennaLookingNorth({5.0, 5.0, 1.0});
  const Link direct = a.ComputeLink(0, T, 866.3e6, false);
  EXPECT_NEAR(none.ComputeLink(0, T, 866.3e6).tag_power_dbm, direct.tag_power_dbm, 1e-9);
  EXPECT_DOUBLE_EQ(a.ComputeLink(0, T, 866.3e6).tag_power_dbm,
                   b.ComputeLink(0, T, 866.3e6).tag_power_dbm);
  EXPECT_NE(a.ComputeLink(0, T, 866.3e6).tag_power_dbm, direct.tag_power_dbm);
  EXPECT_NE(a.ComputeLink(0, T, 866.3e6).tag_power_dbm, c.ComputeLink(0, T, 866.3e6).tag_power_dbm);
}

TEST(RfDiffuseTest, RicianMeanPowerFadesAndSpatialCorrelation) {
  // Tag at boresight, broadside: the direct path has the peak gains, so the mean power is the
  // direct power times (1 + share / K), share = the mean antenna pattern over the isotropic
  // arrival directions. The antenna backs away along its boresight (2 m in 2 cm steps, many
  // independent fades) for 40 seeds; the diffuse amplitude falls as 1/d like the direct one.
  const Scenario s = OneTagScenario({5.0, 6.0, 1.0});
  const World world(s);
  const double k_db = 0.0;
  double sum_lin = 0.0, sum_db = 0.0, sum_db2 = 0.0, near_diff = 0.0;
  int n = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    const ReaderModel r(world, DiffuseOnly(8, k_db), seed);
    for (int i = 0; i < 100; ++i) {
      const Eigen::Isometry3d T = AntennaLookingNorth({5.0, 5.0 - 0.02 * i, 1.0});
      const double p = r.ComputeLink(0, T, 866.3e6).tag_power_dbm;
      const double rel = p - r.ComputeLink(0, T, 866.3e6, false).tag_power_dbm;
      sum_lin += std::pow(10.0, rel / 10.0);
      sum_db += rel;
      sum_db2 += rel * rel;
      ++n;
      // 1 mm further: nearly the same field (correlation length about lambda / 2).
      const Eigen::Isometry3d T1 = AntennaLookingNorth({5.001, 5.0 - 0.02 * i, 1.0});
      near_diff += std::abs(r.ComputeLink(0, T1, 866.3e6).tag_power_dbm - p);
    }
  }
  // Mean pattern over the sphere of directions for cos^1.397 (front) and 0.01 (back):
  // 0.5 * (1 / (q + 1)) + 0.5 * 0.01 = 0.2135 (the front integral of cos^q over a hemisphere).
  const double q = PatternExponent(105.0);
  const double share = 0.5 / (q + 1.0) + 0.5 * 0.01;
  const double mean = sum_lin / n;
  EXPECT_NEAR(mean, 1.0 + share * std::pow(10.0, -k_db / 10.0), 0.05);
  const double std_db = std::sqrt(sum_db2 / n - (sum_db / n) * (sum_db / n));
  EXPECT_GT(std_db, 1.0);         // real fades
  EXPECT_LT(near_diff / n, 0.1);  // smooth in space
}

TEST(RfDiffuseTest, FadesChangeAlongTheRouteAndWithTheChannel) {
  // Along a 1 m pass the diffuse term moves the power by several dB; it differs between the
  // lowest and highest ETSI channel through the excess path lengths (0..4 m).
  const Scenario s = OneTagScenario({5.0, 6.0, 1.0});
  const World world(s);
  const ReaderModel r(world, DiffuseOnly(8, 0.0), 3);
  double lo = 1e9, hi = -1e9, chan = 0.0;
  for (int i = 0; i <= 100; ++i) {
    const Eigen::Isometry3d T = AntennaLookingNorth({4.5 + 0.01 * i, 5.0, 1.0});
    const double rel = r.ComputeLink(0, T, 866.3e6).tag_power_dbm -
                       r.ComputeLink(0, T, 866.3e6, false).tag_power_dbm;
    lo = std::min(lo, rel);
    hi = std::max(hi, rel);
    chan = std::max(chan, std::abs(r.ComputeLink(0, T, 865.7e6).tag_power_dbm -
                                   r.ComputeLink(0, T, 867.5e6).tag_power_dbm));
  }
  EXPECT_GT(hi - lo, 3.0);
  EXPECT_GT(chan, 0.1);
}

TEST(RfDiffuseTest, OptionsAreValidated) {
  RfOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.diffuse_waves = -1;
  EXPECT_NE(o.Validate().find("diffuse_waves"), std::string::npos);
  o = RfOptions();
  o.diffuse_excess_path_m = -1.0;
  EXPECT_NE(o.Validate().find("diffuse_excess_path_m"), std::string::npos);
}

}  // namespace
}  // namespace monitor_sim
