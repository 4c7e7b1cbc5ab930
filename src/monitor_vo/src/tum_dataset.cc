#include "monitor_vo/tum_dataset.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "monitor_common/csv.h"

namespace monitor_vo {

using monitor_common::InputError;

std::vector<TimedFile> ReadTumList(const std::string& list_path, const std::string& dir) {
  std::ifstream in(list_path);
  if (!in) throw InputError(list_path + ": cannot open file");
  std::vector<TimedFile> out;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::string where = list_path + ":" + std::to_string(line_number) + ": ";
    std::istringstream fields(line);
    std::string stamp, name, extra;
    if (!(fields >> stamp >> name)) throw InputError(where + "expected 'timestamp filename'");
    if (fields >> extra) throw InputError(where + "more than 2 fields on the line");
    TimedFile tf;
    try {
      size_t used = 0;
      tf.t_s = std::stod(stamp, &used);
      if (used != stamp.size()) throw std::invalid_argument(stamp);
    } catch (const std::exception&) {
      throw InputError(where + "bad timestamp '" + stamp + "'");
    }
    if (!std::isfinite(tf.t_s)) throw InputError(where + "non-finite timestamp");
    if (!out.empty() && tf.t_s <= out.back().t_s) {
      throw InputError(where + "timestamp does not increase (" + stamp + ")");
    }
    tf.path = dir + "/" + name;
    tf.where = list_path + ":" + std::to_string(line_number);
    out.push_back(tf);
  }
  if (out.empty()) throw InputError(list_path + ": no entries");
  return out;
}

std::vector<RgbdPair> AssociateRgbd(const std::vector<TimedFile>& rgb,
                                    const std::vector<TimedFile>& depth, double max_difference_s,
                                    int* skipped) {
  std::vector<RgbdPair> out;
  int missing = 0;
  for (const TimedFile& c : rgb) {
    auto it = std::lower_bound(depth.begin(), depth.end(), c.t_s,
                               [](const TimedFile& d, double t) { return d.t_s < t; });
    const TimedFile* best = nullptr;
    if (it != depth.end()) best = &*it;
    if (it != depth.begin()) {
      const TimedFile* prev = &*(it - 1);
      if (!best || std::fabs(prev->t_s - c.t_s) < std::fabs(best->t_s - c.t_s)) best = prev;
    }
    if (!best || std::fabs(best->t_s - c.t_s) > max_difference_s) {
      ++missing;
      continue;
    }
    out.push_back({c.t_s, c.path, best->path, c.where, best->where});
  }
  if (skipped) *skipped = missing;
  return out;
}

cv::Mat ReadColourImage(const std::string& path) {
  if (!std::ifstream(path)) throw InputError(path + ": cannot open file");
  cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (image.empty()) throw InputError(path + ": cannot read image");
  if (image.depth() != CV_8U ||
      (image.channels() != 1 && image.channels() != 3 && image.channels() != 4)) {
    throw InputError(path + ": expected an 8-bit grey, BGR or BGRA image");
  }
  return image;
}

cv::Mat ReadDepthImage(const std::string& path) {
  if (!std::ifstream(path)) throw InputError(path + ": cannot open file");
  cv::Mat image = cv::imread(path, cv::IMREAD_ANYDEPTH);
  if (image.empty()) throw InputError(path + ": cannot read image");
  if (image.type() != CV_16UC1) throw InputError(path + ": expected a 16-bit single-channel PNG");
  return image;
}

}  // namespace monitor_vo
