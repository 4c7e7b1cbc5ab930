#include "monitor_sarfid/synthetic.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace monitor_sarfid {

Eigen::Isometry3d SyntheticAntennaPose(const SyntheticPass& pass, int port, double t_s) {
  const monitor_common::AntennaSpec& spec = monitor_common::AntennaByPort(port);
  const double phi = monitor_common::ModelArmAngle(pass.motion, t_s, spec.arm);
  const Eigen::Isometry3d T_world_base =
      monitor_common::PlanarPose(pass.x_start_m + pass.speed_m_s * t_s, pass.path_y_m, 0.0);
  return monitor_common::T_world_antenna(pass.geometry, T_world_base, port, phi);
}

std::vector<Observation> SimulateTagReads(const Eigen::Vector3d& p_world_tag,
                                          const SyntheticPass& pass, std::mt19937* rng) {
  constexpr double kPi = 3.14159265358979323846;
  std::uniform_real_distribution<double> uniform_phase(0.0, 2.0 * kPi);
  std::normal_distribution<double> noise(0.0, pass.phase_noise_rad);
  std::map<std::pair<int, int>, double> phi0;
  for (int port : pass.ports) {
    for (size_t c = 0; c < pass.channels_hz.size(); ++c) phi0[{port, int(c)}] = uniform_phase(*rng);
  }
  const double cos_beam = std::cos(pass.beam_half_angle_deg * kPi / 180.0);
  std::vector<Observation> visible;
  const int n_slots = static_cast<int>(pass.duration_s / pass.read_period_s);
  for (int slot = 0; slot < n_slots; ++slot) {
    const double t = slot * pass.read_period_s;
    const int port = pass.ports[slot % pass.ports.size()];
    const Eigen::Isometry3d T = SyntheticAntennaPose(pass, port, t);
    const Eigen::Vector3d v = p_world_tag - T.translation();
    const double d = v.norm();
    const Eigen::Vector3d boresight = T.linear().col(0);
    if (d > pass.max_range_m || v.dot(boresight) < cos_beam * d) continue;
    Observation o;
    o.t_s = t;
    o.antenna = port;
    const int channel = static_cast<int>(t / pass.channel_dwell_s) % pass.channels_hz.size();
    o.frequency_hz = pass.channels_hz[channel];
    o.p_world_antenna = T.translation();
    o.boresight_world = boresight;
    const double cos_off = v.dot(boresight) / d;
    o.rssi_dbm = -30.0 - 20.0 * std::log10(d) + 10.0 * std::log10(std::max(1e-3, cos_off));
    o.phase_rad = phi0[{port, channel}];  // the ideal phase is added below, after the draw
    visible.push_back(o);
  }
  std::vector<Observation> reads;
  if (static_cast<int>(visible.size()) <= pass.reads_per_tag) {
    reads = visible;
  } else {
    std::vector<int> idx(visible.size());
    for (size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<int>(i);
    std::shuffle(idx.begin(), idx.end(), *rng);
    idx.resize(pass.reads_per_tag);
    std::sort(idx.begin(), idx.end());
    for (int i : idx) reads.push_back(visible[i]);
  }
  for (auto& o : reads) {
    const double d = (p_world_tag - o.p_world_antenna).norm();
    const double phase = 4.0 * kPi * o.frequency_hz * d / kSpeedOfLight + o.phase_rad + noise(*rng);
    o.phase_rad = std::fmod(std::fmod(phase, 2.0 * kPi) + 2.0 * kPi, 2.0 * kPi);
    if (o.phase_rad >= 2.0 * kPi) o.phase_rad = 0.0;
  }
  return reads;
}

}  // namespace monitor_sarfid
