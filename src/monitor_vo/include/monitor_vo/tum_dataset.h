// RGB-D sequences in the TUM layout: DIR/rgb.txt and DIR/depth.txt ("timestamp filename" lines,
// '#' comments), images under DIR/rgb/ and DIR/depth/. Colour and depth are associated by nearest
// timestamp (each colour frame takes the nearest depth frame within max_difference_s).
#ifndef MONITOR_VO_TUM_DATASET_H_
#define MONITOR_VO_TUM_DATASET_H_

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace monitor_vo {

struct TimedFile {
  double t_s = 0.0;
  std::string path;   // absolute or relative to the working directory (DIR prefixed)
  std::string where;  // "list_file:line" of the entry, for messages
};

struct RgbdPair {
  double t_s = 0.0;  // colour timestamp
  std::string rgb_path;
  std::string depth_path;
  std::string rgb_where, depth_where;  // "list_file:line" of each entry
};

// Reads a TUM list file; paths are prefixed with `dir`. Throws monitor_common::InputError
// ("file:line: what") on a malformed line, a non-finite or decreasing timestamp, and on a list with
// no entry.
std::vector<TimedFile> ReadTumList(const std::string& list_path, const std::string& dir);

// Nearest-timestamp association; colour frames without a depth frame within max_difference_s are
// skipped (their number in *skipped when non-null).
std::vector<RgbdPair> AssociateRgbd(const std::vector<TimedFile>& rgb,
                                    const std::vector<TimedFile>& depth, double max_difference_s,
                                    int* skipped = nullptr);

// Reads one colour (8-bit, 1/3/4 channels) and one 16-bit depth image. Throws InputError naming the
// file when it cannot be read or has the wrong type.
cv::Mat ReadColourImage(const std::string& path);
cv::Mat ReadDepthImage(const std::string& path);

}  // namespace monitor_vo

#endif  // MONITOR_VO_TUM_DATASET_H_
