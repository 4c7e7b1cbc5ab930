#include "monitor_sarfid/sarfid.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <set>

#include <Eigen/Eigenvalues>

#include "ncc_kernel.h"

namespace monitor_sarfid {
namespace {

constexpr double kPi = 3.14159265358979323846;

// sin and cos to ~1e-9 without a libm call: round to the nearest quadrant, then polynomials on
// [-pi/4, pi/4]. Branch-free so the compiler keeps the sample loop tight.
inline void FastSinCos(double x, double* sin_out, double* cos_out) {
  constexpr double kTwoOverPi = 0.63661977236758134308;
  constexpr double kPiOver2Hi = 1.57079632679489655800;
  constexpr double kPiOver2Lo = 6.12323399573676603587e-17;
  const double q = std::nearbyint(x * kTwoOverPi);
  const double y = (x - q * kPiOver2Hi) - q * kPiOver2Lo;
  const double y2 = y * y;
  const double sy =
      y * (1.0 + y2 * (-1.0 / 6 + y2 * (1.0 / 120 + y2 * (-1.0 / 5040 + y2 * (1.0 / 362880)))));
  const double cy =
      1.0 + y2 * (-0.5 +
                  y2 * (1.0 / 24 + y2 * (-1.0 / 720 + y2 * (1.0 / 40320 + y2 * (-1.0 / 3628800)))));
  const int n = static_cast<int>(static_cast<long long>(q) & 3);
  const bool swap = n & 1;
  const double sign_s = (n & 2) ? -1.0 : 1.0;
  const double sign_c = ((n + 1) & 2) ? -1.0 : 1.0;
  *sin_out = sign_s * (swap ? cy : sy);
  *cos_out = sign_c * (swap ? sy : cy);
}

double WrapPi(double a) { return std::remainder(a, 2.0 * kPi); }

std::vector<int> FreeAxes(const Box& box) {
  std::vector<int> axes;
  for (int a = 0; a < 3; ++a) {
    if (box.max[a] - box.min[a] > 1e-9) axes.push_back(a);
  }
  return axes;
}

Eigen::Vector3d Clamp(const Eigen::Vector3d& p, const Box& box) {
  return p.cwiseMax(box.min).cwiseMin(box.max);
}

// Channel ids: frequencies sorted, consecutive ones within the tolerance share an id.
std::map<double, int> ChannelIds(const std::vector<Observation>& obs, double tolerance_hz) {
  std::set<double> freqs;
  for (const auto& o : obs) freqs.insert(o.frequency_hz);
  std::map<double, int> ids;
  int id = -1;
  double last = -1e300;
  for (double f : freqs) {
    if (f - last > tolerance_hz) ++id;
    ids[f] = id;
    last = f;
  }
  return ids;
}

}  // namespace

std::string SolverOptions::Validate() const {
  using monitor_common::Check;
  return Check()
      .OneOf("method", method, {"sarfid", "hologram"})
      .That(min_reads >= 2, "min_reads", "must be >= 2")
      .NonNegative("rssi_window_db", rssi_window_db)
      .NonNegative("resolve_window_db", resolve_window_db)
      .NonNegative("feasible_window_db", feasible_window_db)
      .NonNegative("min_window_reads", min_window_reads)
      .NonNegative("min_phase_differences", min_phase_differences)
      .InRange("retry_below_quality", retry_below_quality, 0.0, 1.0)
      .That(min_positions >= 2, "min_positions", "must be >= 2")
      .NonNegative("min_aperture_m", min_aperture_m)
      .InRange("phase_center_offset_m", phase_center_offset_m, -0.5, 0.5)
      .NonNegative("channel_tolerance_hz", channel_tolerance_hz)
      .NonNegative("merge_distance_m", merge_distance_m)
      .InRange("outlier_phase_rad", outlier_phase_rad, 1e-3, kPi)
      .InRange("rssi_weight_floor", rssi_weight_floor, 0.0, 1.0)
      .InRange("max_aspect_deg", max_aspect_deg, 1.0, 180.0)
      .Positive("max_range_m", max_range_m)
      .InRange("beam_half_angle_deg", beam_half_angle_deg, 1.0, 180.0)
      .InRange("beam_margin_deg", beam_margin_deg, 0.0, 180.0)
      .InRange("feasible_fraction", feasible_fraction, 0.0, 1.0)
      .Positive("feasibility_step_m", feasibility_step_m)
      .Positive("coarse_step_m", coarse_step_m)
      .That(max_coarse_cells >= 1, "max_coarse_cells", "must be >= 1")
      .That(coarse_max_samples >= 4, "coarse_max_samples", "must be >= 4")
      .NonNegative("coarse_subaperture_m", coarse_subaperture_m)
      .That(level_count >= 0 && level_count <= 6, "level_count", "must be in 0..6")
      .That(level_keep >= 1, "level_keep", "must be >= 1")
      .That(pso_seeds >= 1, "pso_seeds", "must be >= 1")
      .Positive("peak_separation_m", peak_separation_m)
      .That(refine_peaks >= 1, "refine_peaks", "must be >= 1")
      .That(pso_particles >= 1, "pso_particles", "must be >= 1")
      .That(pso_iterations >= 0, "pso_iterations", "must be >= 0")
      .InRange("pso_inertia", pso_inertia, 0.0, 1.0)
      .NonNegative("pso_cognitive", pso_cognitive)
      .NonNegative("pso_social", pso_social)
      .Positive("refine_step_m", refine_step_m)
      .Positive("refine_min_step_m", refine_min_step_m)
      .That(refine_min_step_m <= refine_step_m, "refine_min_step_m", "must be <= refine_step_m")
      .That(robust_iterations >= 0, "robust_iterations", "must be >= 0")
      .Positive("robust_scale_rad", robust_scale_rad)
      .OneOf("combine", combine, {"magnitude", "power"})
      .Positive("hessian_step_m", hessian_step_m)
      .Positive("min_phase_std_rad", min_phase_std_rad)
      .Positive("ambiguous_sigma_m", ambiguous_sigma_m)
      .InRange("ambiguous_peak_ratio", ambiguous_peak_ratio, 0.0, 1.0)
      .NonNegative("ambiguous_peak_distance_m", ambiguous_peak_distance_m)
      .InRange("hologram_step_m", hologram_step_m, 1e-4, 0.01)
      .Nested("balanced_aperture", balanced_aperture.Validate())
      .error();
}

bool Box::Contains(const Eigen::Vector3d& p) const {
  return (p.array() >= min.array() - 1e-12).all() && (p.array() <= max.array() + 1e-12).all();
}

const char* StatusName(TagStatus status) {
  switch (status) {
    case TagStatus::kOk:
      return "ok";
    case TagStatus::kInsufficient:
      return "insufficient";
    case TagStatus::kAmbiguous:
      return "ambiguous";
  }
  return "unknown";
}

Eigen::Vector3d Aperture(const std::vector<Observation>& observations) {
  if (observations.empty()) return Eigen::Vector3d::Zero();
  Eigen::Vector3d lo = observations.front().p_world_antenna, hi = lo;
  for (const auto& o : observations) {
    lo = lo.cwiseMin(o.p_world_antenna);
    hi = hi.cwiseMax(o.p_world_antenna);
  }
  return hi - lo;
}

MatchingFunction::MatchingFunction(const std::vector<Observation>& observations,
                                   const SolverOptions& options, bool raw,
                                   double feasible_min_rssi_dbm)
    : power_(options.combine == "power" && !raw),
      aspect_cut_(!raw && options.max_aspect_deg < 180.0),
      cos_aspect_(std::cos(options.max_aspect_deg * kPi / 180.0)) {
  const std::map<double, int> channel = ChannelIds(observations, options.channel_tolerance_hz);
  std::vector<int> order(observations.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const Observation& oa = observations[a];
    const Observation& ob = observations[b];
    const int ca = channel.at(oa.frequency_hz), cb = channel.at(ob.frequency_hz);
    if (oa.antenna != ob.antenna) return oa.antenna < ob.antenna;
    if (ca != cb) return ca < cb;
    return oa.t_s < ob.t_s;
  });
  double max_rssi = -1e300;
  for (const auto& o : observations) max_rssi = std::max(max_rssi, o.rssi_dbm);
  const double merge_m = raw ? 1e-9 : options.merge_distance_m;

  size_t i = 0;
  while (i < order.size()) {
    const Observation& first = observations[order[i]];
    const int ch = channel.at(first.frequency_hz);
    size_t end = i;
    double f_sum = 0.0;
    while (end < order.size() && observations[order[end]].antenna == first.antenna &&
           channel.at(observations[order[end]].frequency_hz) == ch) {
      f_sum += observations[order[end]].frequency_hz;
      ++end;
    }
    seq_begin_.push_back(static_cast<int>(x_.size()));
    seq_k_.push_back(4.0 * kPi * (f_sum / (end - i)) / kSpeedOfLight);
    // Groups of consecutive reads at (nearly) the same antenna position.
    size_t g = i;
    while (g < end) {
      const Eigen::Vector3d p0 = observations[order[g]].p_world_antenna;
      size_t ge = g + 1;
      while (ge < end && (observations[order[ge]].p_world_antenna - p0).norm() <= merge_m) ++ge;
      std::complex<double> sum(0.0, 0.0);
      for (size_t k = g; k < ge; ++k) sum += std::polar(1.0, observations[order[k]].phase_rad);
      std::vector<size_t> kept;
      if (!raw && ge - g >= 3) {
        const double mean_arg = std::arg(sum);
        std::complex<double> kept_sum(0.0, 0.0);
        for (size_t k = g; k < ge; ++k) {
          const double ph = observations[order[k]].phase_rad;
          if (std::abs(WrapPi(ph - mean_arg)) <= options.outlier_phase_rad) {
            kept.push_back(k);
            kept_sum += std::polar(1.0, ph);
          }
        }
        dropped_reads_ += static_cast<int>((ge - g) - kept.size());
        sum = kept_sum;
      } else {
        for (size_t k = g; k < ge; ++k) kept.push_back(k);
      }
      if (!kept.empty() && std::abs(sum) > 1e-12) {
        Eigen::Vector3d p = Eigen::Vector3d::Zero();
        double amp = 0.0;
        double strongest = -std::numeric_limits<double>::infinity();
        for (size_t k : kept) {
          p += observations[order[k]].p_world_antenna;
          strongest = std::max(strongest, observations[order[k]].rssi_dbm);
          amp += std::pow(10.0, (observations[order[k]].rssi_dbm - max_rssi) / 20.0);
        }
        p /= static_cast<double>(kept.size());
        amp /= static_cast<double>(kept.size());
        double w_num, w_den;
        const std::complex<double> unit = sum / std::abs(sum);
        if (raw) {
          w_num = std::abs(sum);
          w_den = static_cast<double>(kept.size());
        } else {
          const double coherence = std::abs(sum) / static_cast<double>(kept.size());
          const double a = options.rssi_weighting ? std::max(options.rssi_weight_floor, amp) : 1.0;
          w_num = a * coherence;
          w_den = a * coherence;
        }
        x_.push_back(p.x());
        y_.push_back(p.y());
        z_.push_back(p.z());
        c0_.push_back(w_num * unit.real());
        s0_.push_back(w_num * unit.imag());
        wn0_.push_back(w_den);
        positions_.push_back(p);
        boresights_.push_back(observations[order[g]].boresight_world);
        if (strongest >= feasible_min_rssi_dbm) {
          feasible_positions_.push_back(p);
          feasible_boresights_.push_back(boresights_.back());
        }
        bx_.push_back(boresights_.back().x());
        by_.push_back(boresights_.back().y());
        bz_.push_back(boresights_.back().z());
      }
      g = ge;
    }
    i = end;
  }
  seq_begin_.push_back(static_cast<int>(x_.size()));
  // Every sample (empty: the accessors give positions_ / boresights_) when all of them define the
  // volume, or when fewer than min_positions would.
  if (feasible_positions_.size() == positions_.size() ||
      static_cast<int>(feasible_positions_.size()) < options.min_positions) {
    feasible_positions_.clear();
    feasible_boresights_.clear();
  }
  c_ = c0_;
  s_ = s0_;
  wn_ = wn0_;

  // Coarse function: every stride-th sample of each sequence, and with coarse_subaperture_m the
  // sequence cut into sub-apertures of at most that length, whose NCCs are summed incoherently
  // (docs/sarfid.md, "Speed": a lower-resolution function with the same peak, smooth enough for
  // a coarse grid). Sub-apertures of a single sample carry no position information: left out.
  const int n = static_cast<int>(x_.size());
  const int stride = std::max(1, (n + options.coarse_max_samples - 1) / options.coarse_max_samples);
  const double sub_m = raw ? 0.0 : options.coarse_subaperture_m;
  for (int q = 0; q + 1 < static_cast<int>(seq_begin_.size()); ++q) {
    std::vector<int> picked;
    for (int k = seq_begin_[q]; k < seq_begin_[q + 1]; k += stride) picked.push_back(k);
    size_t a = 0;
    while (a < picked.size()) {
      size_t b = a + 1;
      if (sub_m > 0.0) {
        const Eigen::Vector3d p0(x_[picked[a]], y_[picked[a]], z_[picked[a]]);
        while (b < picked.size() &&
               (Eigen::Vector3d(x_[picked[b]], y_[picked[b]], z_[picked[b]]) - p0).norm() <= sub_m)
          ++b;
        if (b - a < 2) {
          a = b;
          continue;
        }
      } else {
        b = picked.size();
      }
      cseq_begin_.push_back(static_cast<int>(cx_.size()));
      cseq_k_.push_back(seq_k_[q]);
      for (size_t r = a; r < b; ++r) {
        const int k = picked[r];
        cx_.push_back(x_[k]);
        cy_.push_back(y_[k]);
        cz_.push_back(z_[k]);
        cc_.push_back(c0_[k]);
        cs_.push_back(s0_[k]);
        cw_.push_back(wn0_[k]);
        cbx_.push_back(bx_[k]);
        cby_.push_back(by_[k]);
        cbz_.push_back(bz_[k]);
      }
      a = b;
    }
  }
  cseq_begin_.push_back(static_cast<int>(cx_.size()));
  Pack(seq_begin_, seq_k_, x_.data(), y_.data(), z_.data(), c_.data(), s_.data(), wn_.data(),
       bx_.data(), by_.data(), bz_.data(), &packed_);
  Pack(cseq_begin_, cseq_k_, cx_.data(), cy_.data(), cz_.data(), cc_.data(), cs_.data(), cw_.data(),
       cbx_.data(), cby_.data(), cbz_.data(), &packed_coarse_);
}

void MatchingFunction::Pack(const std::vector<int>& begin, const std::vector<double>& seq_k,
                            const double* x, const double* y, const double* z, const double* c,
                            const double* s, const double* wn, const double* bx, const double* by,
                            const double* bz, PackedSamples* out) const {
  PackedSamples& p = *out;
  p = PackedSamples();
  p.power = power_;
  p.aspect_cut = aspect_cut_;
  p.cos_aspect = static_cast<float>(cos_aspect_);
  const int n = begin.empty() ? 0 : begin.back();
  for (int i = 0; i < n; ++i) p.origin += Eigen::Vector3d(x[i], y[i], z[i]);
  if (n > 0) p.origin /= n;
  double total = 0.0;
  p.seq_begin.push_back(0);
  for (size_t q = 0; q + 1 < begin.size(); ++q) {
    double w = 0.0;
    for (int i = begin[q]; i < begin[q + 1]; ++i) w += wn[i];
    if (w <= 0.0) continue;  // as in EvaluateImpl: a sequence without weight is left out
    for (int i = begin[q]; i < begin[q + 1]; ++i) {
      p.x.push_back(static_cast<float>(x[i] - p.origin.x()));
      p.y.push_back(static_cast<float>(y[i] - p.origin.y()));
      p.z.push_back(static_cast<float>(z[i] - p.origin.z()));
      p.k.push_back(static_cast<float>(seq_k[q]));
      p.c.push_back(static_cast<float>(c[i]));
      p.s.push_back(static_cast<float>(s[i]));
      p.bx.push_back(static_cast<float>(bx[i]));
      p.by.push_back(static_cast<float>(by[i]));
      p.bz.push_back(static_cast<float>(bz[i]));
    }
    p.seq_begin.push_back(static_cast<int>(p.x.size()));
    p.seq_inv_weight.push_back(static_cast<float>(1.0 / w));
    total += w;
  }
  p.inv_total_weight = total > 0.0 ? 1.0 / total : 0.0;
}

double MatchingFunction::EvaluateFast(const Eigen::Vector3d& p_world) const {
  return internal::EvaluatePacked(packed_, p_world);
}

void MatchingFunction::EvaluateMany(const std::vector<Eigen::Vector3d>& points,
                                    std::vector<double>* values, bool coarse) const {
  values->resize(points.size());
  if (points.empty()) return;
  internal::EvaluatePackedMany(coarse ? packed_coarse_ : packed_, points.data(),
                               static_cast<int>(points.size()), values->data());
}

double MatchingFunction::EvaluateImpl(const Eigen::Vector3d& p, const std::vector<int>& begin,
                                      const std::vector<double>& seq_k, const double* x,
                                      const double* y, const double* z, const double* c,
                                      const double* s, const double* wn, const double* bx,
                                      const double* by, const double* bz) const {
  double total = 0.0, weight = 0.0;
  const double px = p.x(), py = p.y(), pz = p.z();
  for (size_t q = 0; q + 1 < begin.size(); ++q) {
    const double k = seq_k[q];
    double re = 0.0, im = 0.0, w = 0.0;
    for (int i = begin[q]; i < begin[q + 1]; ++i) {
      const double dx = px - x[i], dy = py - y[i], dz = pz - z[i];
      const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
      w += wn[i];
      // Aspect cut: a sample seeing the candidate further off boresight than max_aspect_deg adds
      // nothing but still counts in the normalization (so cutting samples never helps a candidate).
      if (aspect_cut_ && dx * bx[i] + dy * by[i] + dz * bz[i] < cos_aspect_ * d) continue;
      double sn, cs;
      FastSinCos(k * d, &sn, &cs);
      re += c[i] * cs + s[i] * sn;
      im += s[i] * cs - c[i] * sn;
    }
    if (w <= 0.0) continue;
    const double mag = std::sqrt(re * re + im * im);
    total += power_ ? mag * mag / w : mag;
    weight += w;
  }
  return weight > 0.0 ? total / weight : 0.0;
}

double MatchingFunction::Evaluate(const Eigen::Vector3d& p_world, bool coarse) const {
  if (coarse) {
    return EvaluateImpl(p_world, cseq_begin_, cseq_k_, cx_.data(), cy_.data(), cz_.data(),
                        cc_.data(), cs_.data(), cw_.data(), cbx_.data(), cby_.data(), cbz_.data());
  }
  return EvaluateImpl(p_world, seq_begin_, seq_k_, x_.data(), y_.data(), z_.data(), c_.data(),
                      s_.data(), wn_.data(), bx_.data(), by_.data(), bz_.data());
}

double MatchingFunction::EvaluateUnweighted(const Eigen::Vector3d& p_world) const {
  return EvaluateImpl(p_world, seq_begin_, seq_k_, x_.data(), y_.data(), z_.data(), c0_.data(),
                      s0_.data(), wn0_.data(), bx_.data(), by_.data(), bz_.data());
}

void MatchingFunction::Reweight(const Eigen::Vector3d& p, double scale_rad) {
  for (size_t q = 0; q + 1 < seq_begin_.size(); ++q) {
    const double k = seq_k_[q];
    std::complex<double> sum(0.0, 0.0);
    std::vector<std::complex<double>> residual_phasors;
    for (int i = seq_begin_[q]; i < seq_begin_[q + 1]; ++i) {
      const double d = (p - Eigen::Vector3d(x_[i], y_[i], z_[i])).norm();
      const std::complex<double> r = std::complex<double>(c0_[i], s0_[i]) * std::polar(1.0, -k * d);
      residual_phasors.push_back(r);
      sum += r;
    }
    const double offset = std::arg(sum);
    for (int i = seq_begin_[q]; i < seq_begin_[q + 1]; ++i) {
      const double res = WrapPi(std::arg(residual_phasors[i - seq_begin_[q]]) - offset);
      const double u = res / scale_rad;
      const double w = 1.0 / (1.0 + u * u);
      c_[i] = w * c0_[i];
      s_[i] = w * s0_[i];
      wn_[i] = w * wn0_[i];
    }
  }
  Pack(seq_begin_, seq_k_, x_.data(), y_.data(), z_.data(), c_.data(), s_.data(), wn_.data(),
       bx_.data(), by_.data(), bz_.data(), &packed_);
}

Box FeasibleBox(const MatchingFunction& f, const SolverOptions& options,
                const std::optional<Box>& volume) {
  Box box;
  const double r = options.max_range_m;
  const auto& pos = f.feasible_positions();
  if (pos.empty()) {
    box.min = Eigen::Vector3d::Ones();
    box.max = Eigen::Vector3d::Zero();
    return box;
  }
  if (volume) {
    box = *volume;
  } else {
    box.min = Eigen::Vector3d::Constant(-1e300);
    box.max = Eigen::Vector3d::Constant(1e300);
  }
  // A point below q_hi - r on an axis is out of range of every position above q_hi, more than
  // 1 - feasible_fraction of them; likewise above q_lo + r.
  const int n = static_cast<int>(pos.size());
  const int k =
      std::clamp(static_cast<int>(std::ceil(options.feasible_fraction * n)) - 1, 0, n - 1);
  for (int a = 0; a < 3; ++a) {
    std::vector<double> c(n);
    for (int i = 0; i < n; ++i) c[i] = pos[i][a];
    std::sort(c.begin(), c.end());
    const double q_hi = c[k], q_lo = c[n - 1 - k];
    box.min[a] = std::max(box.min[a], std::min(q_hi, q_lo) - r);
    box.max[a] = std::min(box.max[a], std::max(q_hi, q_lo) + r);
  }
  return box;
}

namespace {

// IsFeasible's test, set up once for the many blocks of a search: the (up to 32) positions it
// counts, in order, and the limits without a square root per position (the cone test
// v.b >= cos_limit |v| squared; the sign of v.b kept).
class FeasibilityTest {
 public:
  FeasibilityTest(const MatchingFunction& f, const SolverOptions& options) {
    const auto& pos = f.feasible_positions();
    const auto& dir = f.feasible_boresights();
    const int n = static_cast<int>(pos.size());
    const int stride = std::max(1, n / 32);
    for (int i = 0; i < n; i += stride) {
      pos_.push_back(pos[i]);
      dir_.push_back(dir[i]);
    }
    const double theta =
        std::min(kPi, (options.beam_half_angle_deg + options.beam_margin_deg) * kPi / 180.0);
    const double cos_limit = std::cos(theta);
    wide_ = cos_limit < 0.0;
    cos2_ = cos_limit * cos_limit;
    cos_theta_ = cos_limit;
    sin_theta_ = std::sin(theta);
    r2_ = options.max_range_m * options.max_range_m;
    needed_ = options.feasible_fraction * static_cast<double>(pos_.size()) - 1e-9;
  }

  // Decided as soon as the count of positions seeing p reaches the threshold, or can no longer
  // reach it (same answer as counting all of them).
  bool operator()(const Eigen::Vector3d& p) const {
    const int total = static_cast<int>(pos_.size());
    if (total == 0) return false;
    int inside = 0;
    for (int i = 0; i < total; ++i) {
      if (inside >= needed_) return true;
      if (inside + (total - i) < needed_) return false;
      const Eigen::Vector3d v = p - pos_[i];
      const double d2 = v.squaredNorm();
      if (d2 > r2_) continue;
      if (d2 > 1e-18) {
        const double dot = v.dot(dir_[i]);
        // dot >= cos_limit * sqrt(d2)
        const bool in_beam =
            wide_ ? dot >= 0.0 || dot * dot <= cos2_ * d2 : dot >= 0.0 && dot * dot >= cos2_ * d2;
        if (!in_beam) continue;
      }
      ++inside;
    }
    return inside >= needed_;
  }

  // For every point within rho of c at once: -1 when operator() rejects each of them, +1 when it
  // accepts each of them, 0 when it cannot tell. Bounds on the count of positions: one that sees
  // some point of the sphere (upper bound), one that sees all of them (lower bound). Seen from a
  // position at distance d > rho, the sphere spans delta = asin(rho / d) around the direction of
  // c: some point is in the cone of half angle theta iff angle(c) <= theta + delta, all are iff
  // angle(c) <= theta - delta. Margins keep rounding on the side of "cannot tell".
  int Classify(const Eigen::Vector3d& c, double rho) const {
    const int total = static_cast<int>(pos_.size());
    if (total == 0) return -1;
    const double r = std::sqrt(r2_), eps = 1e-9;
    int may = 0, sure = 0;
    for (int i = 0; i < total; ++i) {
      const Eigen::Vector3d v = c - pos_[i];
      const double d = v.norm();
      if (d - rho > r + eps) continue;  // out of range of the whole sphere
      if (d <= rho + eps) {             // the sphere holds the position: some point sees it
        ++may;
        continue;
      }
      const double sin_delta = rho / d, cos_delta = std::sqrt(1.0 - sin_delta * sin_delta);
      const double cos_angle = v.dot(dir_[i]) / d;
      // theta + delta >= pi only for theta >= pi / 2 (delta <= pi / 2).
      const bool past_pi = cos_theta_ <= 0.0 && sin_delta >= sin_theta_;
      if (past_pi || cos_angle >= cos_theta_ * cos_delta - sin_theta_ * sin_delta - 1e-12) ++may;
      // theta - delta >= 0; then cos(theta - delta).
      const bool cone_left = cos_theta_ <= 0.0 || sin_delta <= sin_theta_;
      if (d + rho <= r - eps && cone_left &&
          cos_angle >= cos_theta_ * cos_delta + sin_theta_ * sin_delta + 1e-12) {
        ++sure;
      }
    }
    if (may < needed_) return -1;
    if (sure >= needed_) return 1;
    return 0;
  }

 private:
  std::vector<Eigen::Vector3d> pos_, dir_;
  bool wide_ = false;  // the widened beam is wider than a half space (cos_limit < 0)
  double cos2_ = 0.0, r2_ = 0.0, needed_ = 0.0;
  double cos_theta_ = 1.0, sin_theta_ = 0.0;  // of the widened beam's half angle
};

}  // namespace

bool IsFeasible(const MatchingFunction& f, const SolverOptions& options, const Eigen::Vector3d& p) {
  return FeasibilityTest(f, options)(p);
}

namespace {

struct Grid {
  Eigen::Vector3i n = Eigen::Vector3i::Ones();
  Eigen::Vector3d cell = Eigen::Vector3d::Zero();
  Box box;
  Eigen::Vector3d Center(int i, int j, int k) const {
    Eigen::Vector3d p;
    const int idx[3] = {i, j, k};
    for (int a = 0; a < 3; ++a) {
      p[a] = n[a] == 1 && box.max[a] - box.min[a] <= 1e-9 ? box.min[a]
                                                          : box.min[a] + (idx[a] + 0.5) * cell[a];
    }
    return p;
  }
};

Grid MakeGrid(const Box& box, double step) {
  Grid g;
  g.box = box;
  for (int a = 0; a < 3; ++a) {
    const double ext = box.max[a] - box.min[a];
    if (ext <= 1e-9) {
      g.n[a] = 1;
      g.cell[a] = 0.0;
    } else {
      g.n[a] = std::max(1, static_cast<int>(std::ceil(ext / step - 1e-9)));
      g.cell[a] = ext / g.n[a];
    }
  }
  return g;
}

// Newton ascent over the free axes: gradient and Hessian by central differences (one batch of
// 1 + 2m + 2m(m-1) evaluations per iteration), the Newton step where the Hessian is negative
// definite and a gradient step otherwise, within a trust radius that starts at max_step, doubles
// (up to max_step) on success and halves on failure; stops below min_step. Unlike a compass
// search it reaches the top of a ridge that is not aligned with the axes.
Eigen::Vector3d NewtonRefine(const MatchingFunction& f, const Box& box,
                             const std::vector<int>& axes, Eigen::Vector3d p, double* value,
                             double max_step, double min_step, int* evaluations) {
  const int m = static_cast<int>(axes.size());
  double best = f.EvaluateFast(p);
  ++*evaluations;
  if (m == 0) {
    *value = best;
    return p;
  }
  const double h = std::max(0.2 * max_step, 1e-4);
  double radius = max_step;
  std::vector<Eigen::Vector3d> points;
  std::vector<double> v;
  for (int it = 0; it < 30 && radius >= min_step; ++it) {
    points.clear();
    for (int i = 0; i < m; ++i) {
      for (double si : {1.0, -1.0}) {
        Eigen::Vector3d q = p;
        q[axes[i]] += si * h;
        points.push_back(q);
      }
      for (int j = 0; j < i; ++j) {
        for (double si : {1.0, -1.0}) {
          for (double sj : {1.0, -1.0}) {
            Eigen::Vector3d q = p;
            q[axes[i]] += si * h;
            q[axes[j]] += sj * h;
            points.push_back(q);
          }
        }
      }
    }
    f.EvaluateMany(points, &v);
    *evaluations += static_cast<int>(points.size());
    Eigen::VectorXd g(m);
    Eigen::MatrixXd H(m, m);
    std::vector<int> diag(m);
    int idx = 0;
    for (int i = 0; i < m; ++i) {
      diag[i] = idx;
      g[i] = (v[idx] - v[idx + 1]) / (2.0 * h);
      H(i, i) = (v[idx] - 2.0 * best + v[idx + 1]) / (h * h);
      idx += 2;
      for (int j = 0; j < i; ++j) {
        H(i, j) = H(j, i) = (v[idx] - v[idx + 1] - v[idx + 2] + v[idx + 3]) / (4.0 * h * h);
        idx += 4;
      }
    }
    Eigen::VectorXd d;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(H);
    if (eig.eigenvalues().maxCoeff() < 0.0) {
      d = -H.ldlt().solve(g);
    } else {
      d = g.norm() > 0.0 ? Eigen::VectorXd(g / g.norm() * radius) : Eigen::VectorXd::Zero(m);
    }
    if (d.norm() > radius) d *= radius / d.norm();
    Eigen::Vector3d q = p;
    for (int i = 0; i < m; ++i) q[axes[i]] += d[i];
    q = Clamp(q, box);
    const double vq = f.EvaluateFast(q);
    ++*evaluations;
    if (vq > best) {
      best = vq;
      const double moved = (q - p).norm();
      p = q;
      if (moved < min_step) break;
      radius = std::min(max_step, 2.0 * radius);
    } else {
      radius *= 0.5;
    }
  }
  *value = best;
  return p;
}

TagEstimate Insufficient(TagEstimate est, const std::string& reason) {
  est.status = TagStatus::kInsufficient;
  est.p_world.setZero();
  est.covariance.setZero();
  est.sigma.setZero();
  est.quality = 0.0;
  est.reason = reason;
  return est;
}

TagEstimate Describe(const std::vector<Observation>& observations) {
  TagEstimate est;
  est.n_reads = static_cast<int>(observations.size());
  std::set<int> antennas;
  for (const auto& o : observations) antennas.insert(o.antenna);
  est.n_antennas = static_cast<int>(antennas.size());
  est.aperture = Aperture(observations);
  if (!observations.empty()) {
    est.first_read_s = observations.front().t_s;
    est.last_read_s = observations.front().t_s;
    for (const auto& o : observations) {
      est.first_read_s = std::min(est.first_read_s, o.t_s);
      est.last_read_s = std::max(est.last_read_s, o.t_s);
    }
  }
  return est;
}

// Covariance from the curvature of the matching function at its peak (docs/sarfid.md).
void Uncertainty(const std::function<double(const Eigen::Vector3d&)>& f, const Box& box,
                 const std::vector<int>& axes, const Eigen::Vector3d& p, double peak, int n_samples,
                 const SolverOptions& options, TagEstimate* est) {
  const int m = static_cast<int>(axes.size());
  const double h = options.hessian_step_m;
  Eigen::MatrixXd a(m, m);
  auto at = [&](int i, double si, int j, double sj) {
    Eigen::Vector3d q = p;
    q[axes[i]] += si * h;
    if (j >= 0) q[axes[j]] += sj * h;
    return f(q);
  };
  for (int i = 0; i < m; ++i) {
    a(i, i) = -(at(i, 1, -1, 0) - 2.0 * peak + at(i, -1, -1, 0)) / (h * h);
    for (int j = 0; j < i; ++j) {
      a(i, j) =
          -(at(i, 1, j, 1) - at(i, 1, j, -1) - at(i, -1, j, 1) + at(i, -1, j, -1)) / (4.0 * h * h);
      a(j, i) = a(i, j);
    }
  }
  const double phase_var = std::max(2.0 * (1.0 - std::min(1.0, peak)),
                                    options.min_phase_std_rad * options.min_phase_std_rad);
  const double extent = std::max(1e-3, (box.max - box.min).maxCoeff());
  const double max_var = extent * extent;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  if (m > 0) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(a);
    Eigen::VectorXd var(m);
    for (int i = 0; i < m; ++i) {
      const double lambda = eig.eigenvalues()[i];
      var[i] = lambda > 0.0 ? std::min(max_var, phase_var / (n_samples * lambda)) : max_var;
    }
    const Eigen::MatrixXd c =
        eig.eigenvectors() * var.asDiagonal() * eig.eigenvectors().transpose();
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < m; ++j) cov(axes[i], axes[j]) = c(i, j);
    }
  }
  est->covariance = cov;
  est->sigma = cov.diagonal().cwiseMax(0.0).cwiseSqrt();
}

// The blocks of feasibility_step_m (or coarse_step_m if larger) of a box that IsFeasible
// accepts: the volume the coarse grid and the exhaustive reference cover.
struct FeasibleBlocks {
  Eigen::Vector3d cell = Eigen::Vector3d::Zero();  // block size (0 on a fixed axis)
  std::vector<Eigen::Vector3d> centres;
};

// hierarchical: chunks of kChunk^3 blocks are first classified at once (FeasibilityTest::
// Classify), and only the blocks of the chunks it cannot tell are tested one by one; the same
// blocks, in the same order, as testing every block (test FeasibleBlocksAreThoseOfTheBlockTest).
FeasibleBlocks FindFeasibleBlocks(const MatchingFunction& f, const SolverOptions& options,
                                  const Box& box, bool hierarchical = true) {
  constexpr int kChunk = 4;
  const Grid blocks = MakeGrid(box, std::max(options.feasibility_step_m, options.coarse_step_m));
  const FeasibilityTest feasible(f, options);
  FeasibleBlocks out;
  out.cell = blocks.cell;
  Eigen::Vector3i chunks;
  for (int a = 0; a < 3; ++a) chunks[a] = (blocks.n[a] + kChunk - 1) / kChunk;
  std::vector<int> state(static_cast<size_t>(chunks.prod()), 0);
  if (hierarchical) {
    for (int ci = 0; ci < chunks[0]; ++ci) {
      for (int cj = 0; cj < chunks[1]; ++cj) {
        for (int ck = 0; ck < chunks[2]; ++ck) {
          // The sphere around the centres of the chunk's blocks.
          const Eigen::Vector3d first = blocks.Center(ci * kChunk, cj * kChunk, ck * kChunk);
          const Eigen::Vector3d last = blocks.Center(std::min(blocks.n[0], (ci + 1) * kChunk) - 1,
                                                     std::min(blocks.n[1], (cj + 1) * kChunk) - 1,
                                                     std::min(blocks.n[2], (ck + 1) * kChunk) - 1);
          state[(ci * chunks[1] + cj) * chunks[2] + ck] =
              feasible.Classify(0.5 * (first + last), 0.5 * (last - first).norm());
        }
      }
    }
  }
  for (int i = 0; i < blocks.n[0]; ++i) {
    for (int j = 0; j < blocks.n[1]; ++j) {
      for (int k = 0; k < blocks.n[2]; ++k) {
        const int chunk = state[((i / kChunk) * chunks[1] + j / kChunk) * chunks[2] + k / kChunk];
        if (chunk < 0) continue;
        const Eigen::Vector3d p = blocks.Center(i, j, k);
        if (chunk > 0 || feasible(p)) out.centres.push_back(p);
      }
    }
  }
  return out;
}

// Centres of the sub[0] x sub[1] x sub[2] cells of a block.
void AppendCells(const Eigen::Vector3d& centre, const Eigen::Vector3d& block,
                 const Eigen::Vector3i& sub, const Eigen::Vector3d& cell,
                 std::vector<Eigen::Vector3d>* points) {
  const Eigen::Vector3d corner = centre - 0.5 * block;
  for (int i = 0; i < sub[0]; ++i) {
    for (int j = 0; j < sub[1]; ++j) {
      for (int k = 0; k < sub[2]; ++k) {
        Eigen::Vector3d p = corner + Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5).cwiseProduct(cell);
        for (int a = 0; a < 3; ++a) {
          if (block[a] <= 0.0) p[a] = centre[a];
        }
        points->push_back(p);
      }
    }
  }
}

}  // namespace

std::vector<Eigen::Vector3d> FeasibleBlockCentres(const MatchingFunction& f,
                                                  const SolverOptions& options, const Box& box,
                                                  bool hierarchical) {
  return FindFeasibleBlocks(f, options, box, hierarchical).centres;
}

Eigen::Vector3d ExhaustiveGridSearch(const MatchingFunction& f, const SolverOptions& options,
                                     const Box& box, double step_m, double* best_value,
                                     bool check_feasible) {
  Eigen::Vector3d best_p = box.min;
  double best = -1.0;
  std::vector<Eigen::Vector3d> points;
  std::vector<double> values;
  auto flush = [&] {
    f.EvaluateMany(points, &values);
    for (size_t i = 0; i < points.size(); ++i) {
      if (values[i] > best) {
        best = values[i];
        best_p = points[i];
      }
    }
    points.clear();
  };
  if (check_feasible) {
    // The solver's feasible blocks, each cut into cells of about step_m.
    const FeasibleBlocks blocks = FindFeasibleBlocks(f, options, box);
    Eigen::Vector3i sub;
    for (int a = 0; a < 3; ++a) {
      sub[a] = blocks.cell[a] > 0.0
                   ? std::max(1, static_cast<int>(std::ceil(blocks.cell[a] / step_m - 1e-9)))
                   : 1;
    }
    const Eigen::Vector3d cell(blocks.cell.x() / sub.x(), blocks.cell.y() / sub.y(),
                               blocks.cell.z() / sub.z());
    for (const Eigen::Vector3d& centre : blocks.centres) {
      AppendCells(centre, blocks.cell, sub, cell, &points);
      if (points.size() >= 8192) flush();
    }
  } else {
    const Grid g = MakeGrid(box, step_m);
    for (int i = 0; i < g.n[0]; ++i) {
      for (int j = 0; j < g.n[1]; ++j) {
        for (int k = 0; k < g.n[2]; ++k) points.push_back(g.Center(i, j, k));
        if (points.size() >= 8192) flush();
      }
    }
  }
  flush();
  *best_value = best;
  return best_p;
}

Eigen::Vector3d RefinePeak(const MatchingFunction& f, const SolverOptions& options, const Box& box,
                           const Eigen::Vector3d& start, double* value) {
  int evaluations = 0;
  return NewtonRefine(f, box, FreeAxes(box), start, value, options.refine_step_m,
                      options.refine_min_step_m, &evaluations);
}

double RssiReference(const std::vector<Observation>& observations) {
  if (observations.empty()) return -std::numeric_limits<double>::infinity();
  // The 90th percentile, not the maximum, so one constructive-multipath spike does not set it.
  std::vector<double> rssi;
  rssi.reserve(observations.size());
  for (const auto& o : observations) rssi.push_back(o.rssi_dbm);
  const size_t k = static_cast<size_t>(0.9 * (rssi.size() - 1));
  std::nth_element(rssi.begin(), rssi.begin() + k, rssi.end());
  return rssi[k];
}

std::vector<Observation> SolverReads(const std::vector<Observation>& all_observations,
                                     const SolverOptions& options, bool* widened) {
  std::vector<Observation> reads = StrongReads(all_observations, options.rssi_window_db);
  bool wide = false;
  // A tag passed at a few dm: its reads 1 m away are 20 dB weaker than the closest ones, and the
  // window keeps too few reads to over-determine it (docs/sarfid.md, step 1).
  if (static_cast<int>(reads.size()) < options.min_window_reads &&
      options.resolve_window_db > options.rssi_window_db) {
    std::vector<Observation> wider = StrongReads(all_observations, options.resolve_window_db);
    if (wider.size() > reads.size()) {
      reads.swap(wider);
      wide = true;
    }
  }
  if (widened) *widened = wide;
  return reads;
}

double FeasibleMinRssi(const std::vector<Observation>& all_observations,
                       const SolverOptions& options) {
  if (options.feasible_window_db >= options.rssi_window_db)
    return -std::numeric_limits<double>::infinity();
  return RssiReference(all_observations) - options.feasible_window_db;
}

std::vector<Observation> StrongReads(const std::vector<Observation>& observations,
                                     double rssi_window_db) {
  if (observations.empty()) return {};
  const double max_rssi = RssiReference(observations);
  std::vector<Observation> strong;
  strong.reserve(observations.size());
  for (const auto& o : observations) {
    if (o.rssi_dbm >= max_rssi - rssi_window_db) strong.push_back(o);
  }
  return strong;
}

namespace {
TagEstimate SolveOnVolume(const std::vector<Observation>& all_observations,
                          const SolverOptions& options, const std::optional<Box>& volume,
                          double feasible_min_rssi, const std::optional<Eigen::Vector3d>& start,
                          bool* infeasible);
}  // namespace

TagEstimate SolveTag(const std::vector<Observation>& all_observations, const SolverOptions& options,
                     const std::optional<Box>& volume,
                     const std::optional<Eigen::Vector3d>& start) {
  if (options.balanced_aperture.enabled && options.method != "hologram") {
    SolverOptions all_reads = options;  // first on every read, then on the balanced aperture
    all_reads.balanced_aperture.enabled = false;
    return SolveOnBalancedAperture(all_observations, options, volume,
                                   SolveTag(all_observations, all_reads, volume, start));
  }
  bool infeasible = false;
  TagEstimate est = SolveOnVolume(all_observations, options, volume,
                                  -std::numeric_limits<double>::infinity(), start, &infeasible);
  // A poor optimum, or no feasible cell at all (docs/sarfid.md, step 5): searched again over the
  // feasible volume of the strong reads only (feasible_window_db), the better NCC (the same
  // matching function) wins. A robot parked 4 m from a tag reads it at 10-20 dB below its near
  // passes, inside the RSSI window; when those reads are more than 1 - feasible_fraction of the
  // samples, the tag's place is out of their range and infeasible: the search returns a
  // compromise (NCC 0.4-0.5), or, when no cell is in range of enough samples, nothing.
  const bool poor =
      est.status != TagStatus::kInsufficient && est.quality < options.retry_below_quality;
  const double strong_min_rssi =
      options.method != "hologram" && options.retry_below_quality > 0.0 && (poor || infeasible)
          ? FeasibleMinRssi(all_observations, options)
          : -std::numeric_limits<double>::infinity();  // no retry
  if (std::isfinite(strong_min_rssi)) {
    TagEstimate retry =
        SolveOnVolume(all_observations, options, volume, strong_min_rssi, start, nullptr);
    const int evaluations = est.evaluations + retry.evaluations;
    if (retry.status != TagStatus::kInsufficient &&
        (est.status == TagStatus::kInsufficient || retry.quality > est.quality)) {
      est = retry;
    }
    est.evaluations = evaluations;
  }
  return est;
}

namespace {
// The search of SolveTag with the feasible volume of the samples with a read of at least
// feasible_min_rssi (-inf: every sample). *infeasible (if given) tells an insufficient result
// that is so only because no cell is feasible.
TagEstimate SolveOnVolume(const std::vector<Observation>& all_observations,
                          const SolverOptions& options, const std::optional<Box>& volume,
                          double feasible_min_rssi, const std::optional<Eigen::Vector3d>& start,
                          bool* infeasible) {
  if (infeasible) *infeasible = false;
  // The reads of the RSSI window, or of the wider resolve window when the former are few
  // (SolverReads); whether the tag is insufficient is decided on the RSSI window's reads.
  bool widened = false;
  std::vector<Observation> observations = SolverReads(all_observations, options, &widened);
  // A calibrated phase centre (docs/sarfid.md): every pose moved along its boresight.
  auto move_phase_centre = [&](std::vector<Observation>* reads) {
    for (auto& o : *reads) o.p_world_antenna += options.phase_center_offset_m * o.boresight_world;
  };
  move_phase_centre(&observations);
  TagEstimate est;
  if (widened) {
    std::vector<Observation> window = StrongReads(all_observations, options.rssi_window_db);
    move_phase_centre(&window);
    est = Describe(window);
  } else {
    est = Describe(observations);
  }
  if (options.method == "hologram") {
    if (!volume) return Insufficient(est, "hologram needs a volume box");
    return SolveTagHologram(all_observations, options, *volume);
  }
  if (est.n_reads < options.min_reads) {
    return Insufficient(est, "too few reads (" + std::to_string(est.n_reads) + ")");
  }
  if (est.aperture.maxCoeff() < options.min_aperture_m)
    return Insufficient(est, "aperture too small");
  if (widened) {  // the tag is described by the reads it is solved on
    const TagEstimate described = Describe(observations);
    est.n_reads = described.n_reads;
    est.n_antennas = described.n_antennas;
    est.aperture = described.aperture;
  }
  MatchingFunction f(observations, options, /*raw=*/false, feasible_min_rssi);
  if (f.num_samples() < options.min_positions) {
    return Insufficient(est,
                        "too few distinct positions (" + std::to_string(f.num_samples()) + ")");
  }
  // Each (antenna, channel) sequence has its own unknown phase offset: only samples beyond the
  // first of their sequence constrain the position (docs/sarfid.md, step 7).
  if (const int differences = f.num_samples() - f.num_sequences();
      differences < options.min_phase_differences) {
    return Insufficient(est, "too few phase differences (" + std::to_string(differences) + ")");
  }
  const Box box = FeasibleBox(f, options, volume);
  est.search_box = box;
  if (((box.max - box.min).array() < -1e-12).any()) {
    if (infeasible) *infeasible = true;
    return Insufficient(est, "no feasible volume");
  }
  const std::vector<int> axes = FreeAxes(box);

  int evaluations = 0;

  // Coarse grid over the feasible cells, in two levels: blocks of feasibility_step_m tested for
  // feasibility, then the feasible blocks cut into cells of about coarse_step_m (enlarged so that
  // there are at most max_coarse_cells) where the matching function is evaluated.
  const FeasibleBlocks blocks = FindFeasibleBlocks(f, options, box);
  if (blocks.centres.empty()) {
    if (infeasible) *infeasible = true;
    return Insufficient(est, "no feasible cell");
  }
  double step = options.coarse_step_m;
  Eigen::Vector3i sub = Eigen::Vector3i::Ones();
  for (;;) {
    double per_block = 1.0;
    for (int a = 0; a < 3; ++a) {
      sub[a] = blocks.cell[a] > 0.0
                   ? std::max(1, static_cast<int>(std::ceil(blocks.cell[a] / step - 1e-9)))
                   : 1;
      per_block *= sub[a];
    }
    if (per_block * blocks.centres.size() <= options.max_coarse_cells || per_block <= 1.0) break;
    step *= 1.1;
  }
  Eigen::Vector3d cell;  // the cell size of the evaluated level (used by the swarm)
  for (int a = 0; a < 3; ++a) cell[a] = blocks.cell[a] / sub[a];
  std::vector<Eigen::Vector3d> cells;
  for (const Eigen::Vector3d& centre : blocks.centres) {
    AppendCells(centre, blocks.cell, sub, cell, &cells);
  }
  std::vector<double> values;
  f.EvaluateMany(cells, &values, /*coarse=*/true);
  evaluations += static_cast<int>(cells.size());
  // The start point (a re-solve's previous estimate) as one more cell, ranked first: its children
  // are evaluated on all samples at the first level and from then on compete as any cell. A
  // balanced-aperture pass keeps few cells, and the coarse function (sub-apertures) ranked the
  // cell of the true peak below them (the live round's tag E2801C02...14, docs/sarfid.md).
  if (start && box.Contains(*start) && IsFeasible(f, options, *start)) {
    cells.push_back(*start);
    values.push_back(std::numeric_limits<double>::infinity());
  }
  // Indices of the best `keep` entries of values, best first (ties: lower index first).
  auto top = [](const std::vector<double>& v, size_t keep) {
    std::vector<int> order(v.size());
    std::iota(order.begin(), order.end(), 0);
    keep = std::min(keep, order.size());
    std::partial_sort(order.begin(), order.begin() + keep, order.end(),
                      [&](int a, int b) { return v[a] > v[b] || (v[a] == v[b] && a < b); });
    order.resize(keep);
    return order;
  };
  // Coarse-to-fine: the best cells are split in 2 along each free axis and the children
  // evaluated on all samples, level_count times (a cell that holds the peak but scores
  // below level_keep others on the coarse grid is the only way to miss it).
  const int free_axes = static_cast<int>(axes.size());
  // The best `keep` cells plus the best cell of each of up to `heads` regions peak_separation_m
  // apart (non-maximum suppression over the top of the ranking): a second peak whose neighbours
  // all rank below the first peak's many cells survives every level (setup C: a peak 21 cm from
  // a slightly lower one was pruned at the first level and never seeded).
  auto diverse = [&](const std::vector<double>& v, const std::vector<Eigen::Vector3d>& at,
                     size_t keep, size_t heads) {
    // The top m of the ranking, best first: nth_element, then a sort of those m only.
    const size_t m = std::min(v.size(), std::max<size_t>(2 * keep, 64));
    std::vector<int> order(v.size());
    std::iota(order.begin(), order.end(), 0);
    auto better = [&](int a, int b) { return v[a] > v[b] || (v[a] == v[b] && a < b); };
    if (m < order.size()) std::nth_element(order.begin(), order.begin() + m, order.end(), better);
    order.resize(m);
    std::sort(order.begin(), order.end(), better);
    std::vector<int> picked(order.begin(), order.begin() + std::min(keep, order.size()));
    std::vector<int> head_ids;
    const double r2 = options.peak_separation_m * options.peak_separation_m;
    for (size_t r = 0; r < order.size() && head_ids.size() < heads; ++r) {
      const Eigen::Vector3d& p = at[order[r]];
      bool far = true;
      for (int h : head_ids) far = far && (p - at[h]).squaredNorm() >= r2;
      if (!far) continue;
      head_ids.push_back(order[r]);
      if (r >= keep) picked.push_back(order[r]);
    }
    return picked;
  };
  for (int level = 0; level < options.level_count; ++level) {
    // Finer levels need fewer candidates: level l keeps level_keep / 2^l cells.
    const std::vector<int> best_cells =
        diverse(values, cells, std::max(options.pso_seeds, options.level_keep >> level),
                static_cast<size_t>(options.pso_seeds));
    const Eigen::Vector3d quarter = 0.25 * cell;
    std::vector<Eigen::Vector3d> children;
    children.reserve(best_cells.size() << free_axes);
    for (int i : best_cells) {
      for (int corner = 0; corner < (1 << free_axes); ++corner) {
        Eigen::Vector3d p = cells[i];
        for (int b = 0; b < free_axes; ++b) {
          p[axes[b]] += (corner >> b & 1 ? 1.0 : -1.0) * quarter[axes[b]];
        }
        children.push_back(p);
      }
    }
    cells.swap(children);
    cell *= 0.5;
    f.EvaluateMany(cells, &values);
    evaluations += static_cast<int>(cells.size());
  }
  // Seeds: the best cells at least two coarse cells apart, best first. Only the top of the
  // ranking is sorted (the whole of it when the top is too clustered to give pso_seeds cells).
  std::vector<Eigen::Vector3d> seeds;
  const double separation = options.peak_separation_m + 1e-9;
  size_t ranked = static_cast<size_t>(32 * options.pso_seeds);
  for (;;) {
    const std::vector<int> order = top(values, ranked);
    seeds.clear();
    for (size_t r = 0; r < order.size() && static_cast<int>(seeds.size()) < options.pso_seeds;
         ++r) {
      const Eigen::Vector3d& p = cells[order[r]];
      bool far = true;
      for (const auto& sd : seeds) far = far && (p - sd).norm() >= separation;
      if (far) seeds.push_back(p);
    }
    if (static_cast<int>(seeds.size()) >= options.pso_seeds || order.size() == cells.size()) break;
    ranked = cells.size();
  }

  // One PSO sub-swarm per seed, each converging to its own peak; the particles of all swarms are
  // evaluated together, one batch per iteration.
  std::mt19937 rng(static_cast<unsigned>(options.seed));
  std::uniform_real_distribution<double> uni(-1.0, 1.0), unit(0.0, 1.0);
  struct Peak {
    double value;
    Eigen::Vector3d p;
  };
  const Eigen::Vector3d half_cell = 0.5 * cell;
  const int np = options.pso_particles;
  const int n_swarms = static_cast<int>(seeds.size());
  std::vector<Eigen::Vector3d> x(np * n_swarms), v(np * n_swarms), pbest(np * n_swarms);
  std::vector<double> pval, xval;
  std::vector<Eigen::Vector3d> gbest(seeds);
  std::vector<double> gval(n_swarms, -1.0);
  for (int sw = 0; sw < n_swarms; ++sw) {
    for (int i = 0; i < np; ++i) {
      const int id = sw * np + i;
      const Eigen::Vector3d offset(uni(rng), uni(rng), uni(rng));
      x[id] = i == 0 ? seeds[sw] : Clamp(seeds[sw] + offset.cwiseProduct(half_cell), box);
      v[id] = Eigen::Vector3d(uni(rng), uni(rng), uni(rng)).cwiseProduct(0.5 * half_cell);
    }
  }
  pbest = x;
  f.EvaluateMany(x, &pval);
  evaluations += static_cast<int>(x.size());
  for (int id = 0; id < np * n_swarms; ++id) {
    const int sw = id / np;
    if (pval[id] > gval[sw]) {
      gval[sw] = pval[id];
      gbest[sw] = x[id];
    }
  }
  for (int it = 0; it < options.pso_iterations; ++it) {
    for (int id = 0; id < np * n_swarms; ++id) {
      const int sw = id / np;
      for (int a = 0; a < 3; ++a) {
        v[id][a] = options.pso_inertia * v[id][a] +
                   options.pso_cognitive * unit(rng) * (pbest[id][a] - x[id][a]) +
                   options.pso_social * unit(rng) * (gbest[sw][a] - x[id][a]);
        v[id][a] = std::clamp(v[id][a], -cell[a], cell[a]);
      }
      x[id] = Clamp(x[id] + v[id], box);
    }
    f.EvaluateMany(x, &xval);
    evaluations += static_cast<int>(x.size());
    for (int id = 0; id < np * n_swarms; ++id) {
      const int sw = id / np;
      if (xval[id] > pval[id]) {
        pval[id] = xval[id];
        pbest[id] = x[id];
        if (xval[id] > gval[sw]) {
          gval[sw] = xval[id];
          gbest[sw] = x[id];
        }
      }
    }
  }
  std::vector<Peak> peaks;
  for (int sw = 0; sw < n_swarms; ++sw) peaks.push_back({gval[sw], gbest[sw]});
  std::sort(peaks.begin(), peaks.end(),
            [](const Peak& a, const Peak& b) { return a.value > b.value; });

  // Local refinement of the best refine_peaks swarm optima (PSO may stop on the flank of a narrow
  // peak, below the optimum of a broader, lower one).
  double best_value = -1.0;
  Eigen::Vector3d best = peaks.front().p;
  for (size_t i = 0; i < std::min<size_t>(options.refine_peaks, peaks.size()); ++i) {
    double v;
    const Eigen::Vector3d p = NewtonRefine(f, box, axes, peaks[i].p, &v, options.refine_step_m,
                                           options.refine_min_step_m, &evaluations);
    peaks[i] = {v, p};
    if (v > best_value) {
      best_value = v;
      best = p;
    }
  }
  est.search_peak = best;
  est.search_value = best_value;
  // Ambiguity resolution (docs/sarfid.md): when other swarm optima score nearly as high as the
  // best and lie far from it, the reads of the wider RSSI window resolve_window_db (too
  // multipath-prone to localize the tag on their own, but many more of them, over a longer
  // aperture) decide between the candidates: each one refined on that wider function, the best
  // there wins. Resolved when the runner-up scores below ambiguous_peak_ratio of it there.
  bool resolved = false;
  if (options.resolve_window_db > options.rssi_window_db && !widened) {
    std::vector<Eigen::Vector3d> candidates{best};
    for (const Peak& peak : peaks) {
      if (peak.value < options.ambiguous_peak_ratio * best_value) continue;
      bool far = true;
      for (const auto& c : candidates) {
        far = far && (peak.p - c).norm() > options.ambiguous_peak_distance_m;
      }
      if (far) candidates.push_back(peak.p);
    }
    std::vector<Observation> wide;
    if (candidates.size() > 1) wide = StrongReads(all_observations, options.resolve_window_db);
    if (wide.size() > observations.size()) {
      for (auto& o : wide) o.p_world_antenna += options.phase_center_offset_m * o.boresight_world;
      const MatchingFunction g(wide, options);
      std::vector<double> wide_value(candidates.size());
      size_t chosen = 0;
      for (size_t c = 0; c < candidates.size(); ++c) {
        NewtonRefine(g, box, axes, candidates[c], &wide_value[c], options.refine_step_m,
                     options.refine_min_step_m, &evaluations);
        if (wide_value[c] > wide_value[chosen]) chosen = c;
      }
      double runner_up = 0.0;
      for (size_t c = 0; c < candidates.size(); ++c) {
        if (c != chosen) runner_up = std::max(runner_up, wide_value[c]);
      }
      resolved = runner_up < options.ambiguous_peak_ratio * wide_value[chosen];
      if (chosen != 0) {
        best = NewtonRefine(f, box, axes, candidates[chosen], &best_value, options.refine_step_m,
                            options.refine_min_step_m, &evaluations);
      }
    }
  }
  // Robust re-weighting of the samples by their residual at the current peak (IRLS).
  for (int it = 0; it < options.robust_iterations; ++it) {
    f.Reweight(best, options.robust_scale_rad);
    best = NewtonRefine(f, box, axes, best, &best_value, 0.5 * options.refine_step_m,
                        options.refine_min_step_m, &evaluations);
  }

  est.p_world = best;
  est.quality = f.EvaluateUnweighted(best);
  // The curvature in double precision (finite differences of a few mm on a ~1e-6 float noise).
  auto exact = [&](const Eigen::Vector3d& p) {
    ++evaluations;
    return f.Evaluate(p);
  };
  Uncertainty(exact, box, axes, best, f.Evaluate(best), f.num_samples(), options, &est);
  est.status = TagStatus::kOk;
  if (est.sigma.maxCoeff() > options.ambiguous_sigma_m) {
    est.status = TagStatus::kAmbiguous;
    est.reason = "flat matching function (sigma " + std::to_string(est.sigma.maxCoeff()) + " m)";
  }
  // A second peak: scores close to the best, lies far from it, and is separated from it by a
  // dip (a point of the segment between them scoring below the ratio); a ridge joining the two
  // is one elongated peak, which the covariance describes.
  auto separated = [&](const Eigen::Vector3d& q, double q_value) {
    for (int i = 1; i < 10; ++i) {
      const Eigen::Vector3d m = best + (q - best) * (i / 10.0);
      if (f.EvaluateUnweighted(m) < options.ambiguous_peak_ratio * q_value) return true;
    }
    return false;
  };
  for (const Peak& peak : peaks) {
    if (resolved) break;
    const double value = f.EvaluateUnweighted(peak.p);
    if ((peak.p - best).norm() > options.ambiguous_peak_distance_m &&
        value >= options.ambiguous_peak_ratio * est.quality && separated(peak.p, value)) {
      est.status = TagStatus::kAmbiguous;
      est.reason = "second peak";
      break;
    }
  }
  est.evaluations = evaluations;
  return est;
}
}  // namespace

TagEstimate SolveTagHologram(const std::vector<Observation>& observations,
                             const SolverOptions& options, const Box& volume) {
  TagEstimate est = Describe(observations);
  if (est.n_reads < options.min_reads) {
    return Insufficient(est, "too few reads (" + std::to_string(est.n_reads) + ")");
  }
  const MatchingFunction f(observations, options, /*raw=*/true);
  est.search_box = volume;
  double value;
  const Eigen::Vector3d coarse = ExhaustiveGridSearch(f, options, volume, 0.01, &value, false);
  Box fine;
  fine.min = Clamp(coarse - Eigen::Vector3d::Constant(0.01), volume);
  fine.max = Clamp(coarse + Eigen::Vector3d::Constant(0.01), volume);
  est.p_world = ExhaustiveGridSearch(f, options, fine, options.hologram_step_m, &value, false);
  est.quality = value;
  est.status = TagStatus::kOk;
  return est;
}

}  // namespace monitor_sarfid
