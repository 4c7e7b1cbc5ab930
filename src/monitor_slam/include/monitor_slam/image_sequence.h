// Image files of a directory as a sequence of places, in natural order.
#ifndef MONITOR_SLAM_IMAGE_SEQUENCE_H_
#define MONITOR_SLAM_IMAGE_SEQUENCE_H_

#include <string>
#include <vector>

namespace monitor_slam {

// Natural order: digit runs compare as numbers ("2.jpg" < "10.jpg", "img9" < "img10"), other
// characters by byte value; ties (e.g. "01" vs "1") by plain string order.
bool NaturalLess(const std::string& a, const std::string& b);

// Regular files of `dir` with an image extension (jpg, jpeg, png, ppm, pgm, bmp, tif, tiff; any
// case), as full paths in natural order of their names. Throws monitor_common::InputError when the
// directory cannot be read or holds no image.
std::vector<std::string> ListImages(const std::string& dir);

}  // namespace monitor_slam

#endif  // MONITOR_SLAM_IMAGE_SEQUENCE_H_
