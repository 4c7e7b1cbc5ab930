// The sarfid_offline tool as a library: reads R.csv and P.csv (DESIGN.md item 1), resolves each
// read's antenna pose, solves every tag and writes T.csv.
#ifndef MONITOR_SARFID_OFFLINE_H_
#define MONITOR_SARFID_OFFLINE_H_

#include <map>
#include <string>
#include <vector>

#include "monitor_common/trajectory.h"
#include "monitor_sarfid/sarfid.h"

namespace monitor_sarfid {

// All solver and incremental parameters (params/sarfid.yaml); the offline tool uses `solver`.
struct IncrementalOptions {
  double burst_gap_s = 2.0;               // a burst ends after this long without reads [s], > 0
  double resolve_aperture_gain_m = 0.20;  // re-solve when the aperture grew by this [m]
  int max_queue = 64;                     // pending solve jobs; more are dropped and counted
  int max_reads_per_tag = 20000;          // older reads of a tag are discarded beyond this

  template <class V>
  void Visit(V& v) {
    v("burst_gap_s", burst_gap_s);
    v("resolve_aperture_gain_m", resolve_aperture_gain_m);
    v("max_queue", max_queue);
    v("max_reads_per_tag", max_reads_per_tag);
  }
  std::string Validate() const;
};

struct SarfidOptions {
  SolverOptions solver;
  IncrementalOptions incremental;

  template <class V>
  void Visit(V& v) {
    v("solver", solver);
    v("incremental", incremental);
  }
  std::string Validate() const;
};

// Why reads were not used; every count is reported, nothing is dropped silently.
struct ReadCounts {
  long long total = 0;
  long long used = 0;
  long long bad_time = 0;         // non-finite time
  long long bad_epc = 0;          // empty or not hexadecimal
  long long bad_phase = 0;        // NaN/inf or outside [0, 2 pi)
  long long bad_rssi = 0;         // NaN/inf
  long long bad_frequency = 0;    // NaN/inf or <= 0
  long long unknown_antenna = 0;  // no poses for that antenna in P.csv
  long long no_pose = 0;          // outside the antenna's pose time span
  long long duplicated = 0;       // same time, EPC, antenna, frequency and phase as an earlier read
  long long out_of_order = 0;     // earlier than the previous read (kept: the pose is per read)
  std::string Summary() const;
};

// P.csv -> one trajectory per antenna port. Throws monitor_common::InputError (file:line) on
// malformed lines, non-finite values, a bad quaternion or a time that does not increase.
std::map<int, monitor_common::Trajectory> LoadAntennaPoses(const std::string& path);

// R.csv -> reads per EPC (upper-case hex) with the antenna pose resolved. Throws InputError on
// malformed lines; bad values are counted in *counts.
std::map<std::string, std::vector<TagRead>> LoadReads(
    const std::string& path, const std::map<int, monitor_common::Trajectory>& poses,
    ReadCounts* counts);

// Parses "xmin,xmax,ymin,ymax,zmin,zmax"; false when malformed or min > max.
bool ParseVolume(const std::string& text, Volume* volume);

// Writes T.csv atomically, one line per tag in EPC order.
void WriteTagsCsv(const std::string& path, const std::vector<TagEstimate>& tags);

}  // namespace monitor_sarfid

#endif  // MONITOR_SARFID_OFFLINE_H_
