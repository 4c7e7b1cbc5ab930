// SARFID: 3D localization of one UHF-RFID tag from the phase of its reads along a synthetic
// aperture (Motroni, D'Avella et al., IEEE J-RFID 2024, Sec. IV, eqs. (5)-(11)), made robust for
// real reader data. See docs/sarfid.md for the method and every parameter.
//
// Phase model: phi = 4 pi f d / c + phi0(antenna, channel) mod 2 pi, d = |p_tag - p_antenna|.
// Reads are grouped per (antenna, channel); within a sequence the normalized cross-correlation
// between measured phasors exp(j phi_i) and hypothetical phasors exp(j 4 pi f d_i(p) / c) has a
// modulus independent of phi0, so the unknown offsets cancel (differential phase). Sequences are
// combined incoherently (sum of moduli weighted by their sample weight), see docs/sarfid.md.
//
// Thread safety: free functions are reentrant; a MatchingFunction is immutable except for
// Reweight() and may be evaluated from several threads when not being reweighted.
#ifndef MONITOR_SARFID_SARFID_H_
#define MONITOR_SARFID_SARFID_H_

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "monitor_common/options.h"
#include "monitor_sarfid/phase_model_aperture.h"

namespace monitor_sarfid {

constexpr double kSpeedOfLight = 299792458.0;  // [m/s]

struct SolverOptions {
  std::string method = "sarfid";  // sarfid | hologram (the plain per-channel baseline)
  // Reads and sequences.
  int min_reads = 12;  // fewer reads of a tag (after the RSSI window): status insufficient
  double rssi_window_db =
      15.0;  // reads weaker than the tag's 90th-percentile RSSI by more: not used [dB]
  double resolve_window_db = 25.0;  // competing peaks: decided on the reads within this window
                                    // of the 90th-percentile RSSI (<= rssi_window_db: off) [dB]
  int min_window_reads = 24;      // fewer reads in the RSSI window: solved on those of the resolve
                                  // window (the status insufficient still by min_reads)
  int min_positions = 6;          // fewer distinct antenna positions: insufficient
  int min_phase_differences = 9;  // fewer samples beyond one per (antenna, channel) sequence:
                                  // insufficient
  double min_aperture_m = 0.15;   // largest aperture extent below this: insufficient [m]
  double phase_center_offset_m = 0.0;    // antenna phase centre moved along the boresight [m]
  double channel_tolerance_hz = 1000.0;  // frequencies closer than this are one channel [Hz]
  double merge_distance_m = 0.005;       // repeated reads closer than this are merged [m]
  double outlier_phase_rad =
      0.6;  // reads this far from their merged group's mean phase are dropped [rad]
  bool rssi_weighting = true;      // weight positions by received amplitude (linear)
  double rssi_weight_floor = 0.1;  // minimum relative amplitude weight, 0..1
  double max_aspect_deg = 180.0;   // samples seeing a candidate further off boresight: unused [deg]
  // Feasible volume (when no --volume box is given, and always as a beam/range test).
  double max_range_m = 3.0;           // maximum read range [m]
  double beam_half_angle_deg = 52.5;  // half of the antenna HPBW (105 deg) [deg]
  double beam_margin_deg = 30.0;      // cone widened by this: tags are read outside the HPBW [deg]
  double feasible_fraction =
      0.7;  // a cell is feasible in the widened beam and range of this fraction of positions
  double retry_below_quality = 0.8;  // an optimum with a lower NCC, or no feasible cell, is
                                     // searched again over the feasible volume of the strong
                                     // reads (0: never)
  double feasible_window_db = 10.0;  // strong reads: within this window of the 90th-percentile
                                     // RSSI (>= rssi_window_db: no retry) [dB]
  // Search: coarse grid, particle swarm from the best cells, local refinement.
  double feasibility_step_m = 0.2;  // blocks tested for feasibility before the coarse grid [m]
  double coarse_step_m = 0.1;       // coarse grid step [m] (enlarged to respect max_coarse_cells)
  int max_coarse_cells = 30000;     // upper bound on the number of coarse cells evaluated
  int coarse_max_samples = 200;     // samples used on the coarse grid (evenly subsampled)
  double coarse_subaperture_m =
      0.3;                         // coarse function: sub-apertures of this length (0: whole) [m]
  int level_count = 3;             // coarse-to-fine levels after the coarse grid (cells halved)
  int level_keep = 256;            // cells kept (and split) at the first level, halved at each
  int pso_seeds = 8;               // best separated cells of the last level, one sub-swarm each
  double peak_separation_m = 0.1;  // distinct peaks: regions this far apart kept at every level,
                                   // and swarm seeds at least this far apart [m]
  int refine_peaks = 2;            // swarm optima refined by the Newton ascent (best first)
  int pso_particles = 4;           // particles per sub-swarm
  int pso_iterations = 6;          // PSO iterations
  double pso_inertia = 0.6;        // velocity inertia
  double pso_cognitive = 1.5;      // pull towards the particle's best
  double pso_social = 1.5;         // pull towards the sub-swarm's best
  int seed = 42;                   // RNG seed (the result is deterministic for a seed)
  double refine_step_m = 0.01;     // trust radius of the Newton refinement [m]
  double refine_min_step_m = 0.0005;  // refinement stops below this step [m]
  // Robustness.
  int robust_iterations = 2;          // IRLS passes re-weighting samples by their phase residual
  double robust_scale_rad = 0.5;      // Cauchy scale of the residual weights [rad]
  std::string combine = "magnitude";  // magnitude | power: how sequence NCCs are summed
  // Uncertainty and status.
  double hessian_step_m = 0.005;       // finite-difference step of the peak curvature [m]
  double min_phase_std_rad = 0.05;     // floor of the phase noise used for the covariance [rad]
  double ambiguous_sigma_m = 0.15;     // any axis sigma above this: status ambiguous [m]
  double ambiguous_peak_ratio = 0.95;  // a second peak above this fraction of the best ...
  double ambiguous_peak_distance_m = 0.15;  // ... further than this: status ambiguous [m]
  // Baseline.
  double hologram_step_m = 0.001;  // hologram: final grid step (after a 1 cm pass) [m]
  // Re-solve on the aperture balanced about the tag (phase_model_aperture.h).
  BalancedApertureOptions balanced_aperture;

  template <class V>
  void Visit(V& v) {
    v("method", method);
    v("min_reads", min_reads);
    v("rssi_window_db", rssi_window_db);
    v("resolve_window_db", resolve_window_db);
    v("min_window_reads", min_window_reads);
    v("min_positions", min_positions);
    v("min_phase_differences", min_phase_differences);
    v("min_aperture_m", min_aperture_m);
    v("phase_center_offset_m", phase_center_offset_m);
    v("channel_tolerance_hz", channel_tolerance_hz);
    v("merge_distance_m", merge_distance_m);
    v("outlier_phase_rad", outlier_phase_rad);
    v("rssi_weighting", rssi_weighting);
    v("rssi_weight_floor", rssi_weight_floor);
    v("max_aspect_deg", max_aspect_deg);
    v("max_range_m", max_range_m);
    v("beam_half_angle_deg", beam_half_angle_deg);
    v("beam_margin_deg", beam_margin_deg);
    v("feasible_fraction", feasible_fraction);
    v("retry_below_quality", retry_below_quality);
    v("feasible_window_db", feasible_window_db);
    v("feasibility_step_m", feasibility_step_m);
    v("coarse_step_m", coarse_step_m);
    v("max_coarse_cells", max_coarse_cells);
    v("coarse_max_samples", coarse_max_samples);
    v("coarse_subaperture_m", coarse_subaperture_m);
    v("level_count", level_count);
    v("level_keep", level_keep);
    v("pso_seeds", pso_seeds);
    v("peak_separation_m", peak_separation_m);
    v("refine_peaks", refine_peaks);
    v("pso_particles", pso_particles);
    v("pso_iterations", pso_iterations);
    v("pso_inertia", pso_inertia);
    v("pso_cognitive", pso_cognitive);
    v("pso_social", pso_social);
    v("seed", seed);
    v("refine_step_m", refine_step_m);
    v("refine_min_step_m", refine_min_step_m);
    v("robust_iterations", robust_iterations);
    v("robust_scale_rad", robust_scale_rad);
    v("combine", combine);
    v("hessian_step_m", hessian_step_m);
    v("min_phase_std_rad", min_phase_std_rad);
    v("ambiguous_sigma_m", ambiguous_sigma_m);
    v("ambiguous_peak_ratio", ambiguous_peak_ratio);
    v("ambiguous_peak_distance_m", ambiguous_peak_distance_m);
    v("hologram_step_m", hologram_step_m);
    v("balanced_aperture", balanced_aperture);
  }
  std::string Validate() const;
};

// One read of a tag with the antenna phase-center pose at its time, in the world (map) frame.
struct Observation {
  double t_s = 0.0;
  int antenna = 0;  // index of the antenna (any stable id)
  double frequency_hz = 0.0;
  double phase_rad = 0.0;  // [0, 2 pi)
  double rssi_dbm = 0.0;
  Eigen::Vector3d p_world_antenna = Eigen::Vector3d::Zero();
  Eigen::Vector3d boresight_world = Eigen::Vector3d::UnitX();  // unit vector, antenna +x
};

// Axis-aligned search box [m]; a bound with min == max fixes that coordinate.
struct Box {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  bool Contains(const Eigen::Vector3d& p) const;
};

enum class TagStatus { kOk = 0, kInsufficient = 1, kAmbiguous = 2 };
const char* StatusName(TagStatus status);  // "ok" | "insufficient" | "ambiguous"

// Names used by the tool and the incremental solver.
using TagRead = Observation;
using Volume = Box;

struct TagEstimate {
  std::string epc;  // set by the callers that know it (offline tool, tag solver)
  TagStatus status = TagStatus::kInsufficient;
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();     // zero when insufficient [m]
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // [m^2]
  Eigen::Vector3d sigma = Eigen::Vector3d::Zero();       // per-axis std [m]
  double quality = 0.0;                                  // NCC peak, 0..1
  int n_reads = 0;                                       // reads given
  int n_antennas = 0;                                    // distinct antennas among them
  Eigen::Vector3d aperture = Eigen::Vector3d::Zero();    // L_X, L_Y, L_Z [m]
  double first_read_s = 0.0;
  double last_read_s = 0.0;
  std::string reason;   // why insufficient or ambiguous ("" when ok)
  int evaluations = 0;  // matching-function evaluations spent
  Box search_box;       // the box the search covered
  // The optimum of the search (grid, swarm, refinement) before the robust re-weighting, and its
  // NCC: what the speed benchmark compares with the exhaustive grid.
  Eigen::Vector3d search_peak = Eigen::Vector3d::Zero();
  double search_value = 0.0;
};

// The samples of a matching function laid out for the single-precision kernels: positions
// relative to `origin` (so that float keeps ~1 um), per-sample wavenumber k = 4 pi f / c of its
// sequence, weighted phasor (c, s), boresight; sequences are contiguous sample ranges.
struct PackedSamples {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // world frame [m]
  std::vector<float> x, y, z, k, c, s, bx, by, bz;
  std::vector<int> seq_begin;         // sequence q: [seq_begin[q], seq_begin[q + 1])
  std::vector<float> seq_inv_weight;  // 1 / (sum of the sequence's weights), for combine power
  double inv_total_weight = 0.0;      // 1 / (sum of all weights)
  bool power = false;                 // combine power instead of magnitude
  bool aspect_cut = false;
  float cos_aspect = -1.0f;
};

// The matching function of one tag (eqs. (5)-(11) per sequence, combined). Samples are the
// merged reads: one per antenna position and sequence.
class MatchingFunction {
 public:
  // raw == true: every read is one sample with weight 1 (the hologram baseline).
  // feasible_min_rssi_dbm: the samples with a read at least this strong define the feasible
  // volume (feasible_positions); all samples when fewer than options.min_positions are.
  MatchingFunction(const std::vector<Observation>& observations, const SolverOptions& options,
                   bool raw = false,
                   double feasible_min_rssi_dbm = -std::numeric_limits<double>::infinity());

  // NCC at a candidate tag position, 0..1. coarse == true uses the evenly subsampled set.
  double Evaluate(const Eigen::Vector3d& p_world, bool coarse = false) const;
  // Same with the robust weights ignored (the reported quality).
  double EvaluateUnweighted(const Eigen::Vector3d& p_world) const;
  // Single-precision versions of Evaluate (relative error ~1e-6, 10-50x faster; what the search
  // uses). EvaluateMany fills values[i] = NCC at points[i] (vectorized over the points).
  double EvaluateFast(const Eigen::Vector3d& p_world) const;
  void EvaluateMany(const std::vector<Eigen::Vector3d>& points, std::vector<double>* values,
                    bool coarse = false) const;
  // Sets each sample's robust weight from its phase residual at p_world (Cauchy kernel).
  void Reweight(const Eigen::Vector3d& p_world, double scale_rad);

  int num_samples() const { return static_cast<int>(x_.size()); }
  int num_sequences() const { return static_cast<int>(seq_begin_.size()) - 1; }
  int num_dropped_reads() const { return dropped_reads_; }
  // Antenna positions and boresights of the samples (for the feasible volume).
  const std::vector<Eigen::Vector3d>& positions() const { return positions_; }
  const std::vector<Eigen::Vector3d>& boresights() const { return boresights_; }
  // The samples that define the feasible volume (FeasibleBox, IsFeasible).
  const std::vector<Eigen::Vector3d>& feasible_positions() const {
    return feasible_positions_.empty() ? positions_ : feasible_positions_;
  }
  const std::vector<Eigen::Vector3d>& feasible_boresights() const {
    return feasible_boresights_.empty() ? boresights_ : feasible_boresights_;
  }

 private:
  double EvaluateImpl(const Eigen::Vector3d& p, const std::vector<int>& begin,
                      const std::vector<double>& seq_k, const double* x, const double* y,
                      const double* z, const double* c, const double* s, const double* wn,
                      const double* bx, const double* by, const double* bz) const;
  bool power_ = false;
  bool aspect_cut_ = false;
  double cos_aspect_ = -1.0;
  std::vector<double> bx_, by_, bz_, cbx_, cby_, cbz_;  // boresights of the samples
  std::vector<int> seq_begin_;  // sample range of sequence i: [begin[i], begin[i+1])
  std::vector<double> seq_k_;   // 4 pi f / c per sequence [rad/m]
  // Samples (structure of arrays): position, weighted phasor (c, s) and normalization weight wn;
  // *0_ without the robust weights.
  std::vector<double> x_, y_, z_, c0_, s0_, wn0_, c_, s_, wn_;
  std::vector<int> cseq_begin_;  // coarse sub-apertures
  std::vector<double> cseq_k_;
  std::vector<double> cx_, cy_, cz_, cc_, cs_, cw_;  // coarse subsample
  std::vector<Eigen::Vector3d> positions_, boresights_;
  std::vector<Eigen::Vector3d> feasible_positions_, feasible_boresights_;  // empty: every sample
  int dropped_reads_ = 0;
  PackedSamples packed_, packed_coarse_;  // current (robust) weights; coarse subsample
  void Pack(const std::vector<int>& begin, const std::vector<double>& seq_k, const double* x,
            const double* y, const double* z, const double* c, const double* s, const double* wn,
            const double* bx, const double* by, const double* bz, PackedSamples* out) const;
};

// Solves one tag. volume: the --volume box (optional). Deterministic for options.seed.
// Reads weaker than the strongest by more than rssi_window_db are left out first. start
// (optional, if feasible): a point the search also starts from, kept at every coarse-to-fine
// level whatever the coarse grid ranks it (a re-solve's previous estimate).
TagEstimate SolveTag(const std::vector<Observation>& observations, const SolverOptions& options,
                     const std::optional<Box>& volume = std::nullopt,
                     const std::optional<Eigen::Vector3d>& start = std::nullopt);

// The plain per-channel hologram baseline: raw reads, NCC per (antenna, channel), incoherent sum,
// exhaustive grid over the box (1 cm, then hologram_step_m around the best 1 cm cell).
TagEstimate SolveTagHologram(const std::vector<Observation>& observations,
                             const SolverOptions& options, const Box& volume);

// The feasible search box of a tag: the volume (if any) intersected with the box of the points
// within max_range_m of at least feasible_fraction of the antenna positions (per-axis quantiles,
// so it contains every cell IsFeasible accepts). Empty (min > max on an axis) when nothing is.
Box FeasibleBox(const MatchingFunction& f, const SolverOptions& options,
                const std::optional<Box>& volume);
// Whether p is inside the widened beam and range of at least feasible_fraction of the positions.
bool IsFeasible(const MatchingFunction& f, const SolverOptions& options, const Eigen::Vector3d& p);

// The centres of the blocks of `box` (feasibility_step_m, or coarse_step_m if larger) whose centre
// IsFeasible accepts, in the order the search uses. hierarchical: chunks of blocks decided at once
// where bounds on the count of positions allow (the default, what the search does); false: every
// block tested (the reference: the same centres).
std::vector<Eigen::Vector3d> FeasibleBlockCentres(const MatchingFunction& f,
                                                  const SolverOptions& options, const Box& box,
                                                  bool hierarchical = true);

// Exhaustive grid search of f over a box with the given step (the reference of the speed
// benchmark), with check_feasible over the solver's feasible blocks (IsFeasible at the centre of
// each block of feasibility_step_m) cut into cells of about step_m. Single-precision evaluation.
// Returns the best cell centre; *best_value its NCC.
Eigen::Vector3d ExhaustiveGridSearch(const MatchingFunction& f, const SolverOptions& options,
                                     const Box& box, double step_m, double* best_value,
                                     bool check_feasible = true);

// The solver's local refinement (compass search from refine_step_m down to refine_min_step_m over
// the free axes of box) from start; *value gets the NCC at the result.
Eigen::Vector3d RefinePeak(const MatchingFunction& f, const SolverOptions& options, const Box& box,
                           const Eigen::Vector3d& start, double* value);

// The 90th percentile of the reads' RSSI (the reference of the RSSI windows) [dBm]; -inf if none.
double RssiReference(const std::vector<Observation>& observations);

// The reads SolveTag localizes a tag on: those of StrongReads(rssi_window_db), or of
// StrongReads(resolve_window_db) when the former are fewer than min_window_reads (*widened true).
std::vector<Observation> SolverReads(const std::vector<Observation>& all_observations,
                                     const SolverOptions& options, bool* widened = nullptr);

// The RSSI a read needs for its sample to define the feasible volume: the reference less
// feasible_window_db; -inf (every sample) when feasible_window_db >= rssi_window_db.
double FeasibleMinRssi(const std::vector<Observation>& all_observations,
                       const SolverOptions& options);

// The reads within rssi_window_db of the 90th percentile of the tag's RSSI.
std::vector<Observation> StrongReads(const std::vector<Observation>& observations,
                                     double rssi_window_db);

// Synthetic aperture of a set of antenna positions: extent per world axis [m].
Eigen::Vector3d Aperture(const std::vector<Observation>& observations);

}  // namespace monitor_sarfid

#endif  // MONITOR_SARFID_SARFID_H_
