// map_server format: a YAML file with the keys
//   image            path of a PGM/PNG/... image, relative to the YAML file's folder (or absolute)
//   resolution       cell side [m], > 0
//   origin           [x, y, yaw] of the lower-left pixel's corner in the map frame [m, m, rad]
//   negate           0/1 (or false/true): invert the image's black/white meaning
//   occupied_thresh  occupancy probability above which a cell is occupied, in (0, 1]
//   free_thresh      occupancy probability below which a cell is free, in [0, occupied_thresh)
//   mode             trinary (default) | scale | raw
// as ROS map_server reads it: a pixel's colour c in 0..255 (the mean of its colour channels) gives
// p = (255 - c) / 255 (p = c / 255 with negate). trinary: p > occupied_thresh -> 100,
// p < free_thresh -> 0, else -1. scale: the same, with values in between mapped linearly to 1..99,
// and a fully transparent pixel (alpha channel 0) -> -1. raw: the value is c itself (255 -> -1).
// The top image row is the top (largest y) of the map.
#ifndef MONITOR_MAP_MAP_IO_H_
#define MONITOR_MAP_MAP_IO_H_

#include <stdexcept>
#include <string>

#include "monitor_map/occupancy_grid.h"

namespace monitor_map {

// Thrown on a bad map file; what() is one line naming the file and the key (or the image).
class MapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class MapMode { kTrinary, kScale, kRaw };
// "trinary" | "scale" | "raw"; throws std::invalid_argument otherwise.
MapMode ParseMapMode(const std::string& mode);
const char* MapModeName(MapMode mode);

struct MapMetadata {
  std::string image_path;  // resolved path of the image
  MapMode mode = MapMode::kTrinary;
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
};

// Loads a map_server YAML and its image. Throws MapError.
OccupancyGrid LoadMap(const std::string& yaml_path, MapMetadata* metadata = nullptr);

// Converts an image (already loaded, 8-bit, 1-4 channels as cv::imread IMREAD_UNCHANGED gives it,
// passed as raw bytes: rows top to bottom, `channels` interleaved) with the map_server rules.
void ImageToGrid(const unsigned char* pixels, int width, int height, int channels,
                 const MapMetadata& metadata, OccupancyGrid* grid);

// Writes `yaml_path` and the image next to it (map_saver conventions), both atomically. trinary:
// occupied (>= 65) black 0, free (0..25) white 254, unknown 205, thresholds 0.65 / 0.196 (what
// ROS map_saver writes); scale: c = 255 - round(2.55 * value), unknown fully transparent (so the
// image is a grey + alpha PNG), thresholds 0.99 / 0.01, which reads back within one percent;
// raw: c = value (unknown -1 -> 255), reads back exactly. The image is `image_name` when given
// (".pgm" or ".png"), else the YAML's stem + ".pgm" (".png" in scale mode). Throws MapError.
void SaveMap(const OccupancyGrid& grid, const std::string& yaml_path,
             MapMode mode = MapMode::kTrinary, const std::string& image_name = "");

}  // namespace monitor_map

#endif  // MONITOR_MAP_MAP_IO_H_
