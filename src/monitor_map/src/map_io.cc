#include "monitor_map/map_io.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <yaml-cpp/yaml.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "monitor_common/atomic_file.h"

namespace monitor_map {
namespace {

std::string Dirname(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash == 0 ? 1 : slash);
}

std::string Basename(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

class YamlKeys {
 public:
  YamlKeys(const YAML::Node& root, std::string file) : root_(root), file_(std::move(file)) {}

  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    std::ostringstream msg;
    msg << file_;
    const YAML::Node node = root_[key];
    if (node && node.Mark().line >= 0) msg << ":" << node.Mark().line + 1;
    msg << ": key '" << key << "': " << what;
    throw MapError(msg.str());
  }

  YAML::Node Required(const std::string& key) const {
    const YAML::Node node = root_[key];
    if (!node || node.IsNull()) throw MapError(file_ + ": key '" + key + "': missing");
    return node;
  }

  template <class T>
  T Scalar(const std::string& key, const char* type_name) const {
    const YAML::Node node = Required(key);
    if (!node.IsScalar()) Fail(key, std::string("expected ") + type_name);
    try {
      return node.as<T>();
    } catch (const YAML::Exception&) {
      Fail(key, std::string("expected ") + type_name + ", got '" + node.Scalar() + "'");
    }
  }

  double Number(const std::string& key) const {
    const double value = Scalar<double>(key, "a number");
    if (!std::isfinite(value)) Fail(key, "must be finite");
    return value;
  }

  bool Has(const std::string& key) const {
    const YAML::Node node = root_[key];
    return node && !node.IsNull();
  }

 private:
  YAML::Node root_;
  std::string file_;
};

int8_t CellFromPixel(double color_avg, double alpha, const MapMetadata& m) {
  if (m.negate) color_avg = 255.0 - color_avg;
  if (m.mode == MapMode::kRaw) return static_cast<int8_t>(static_cast<int>(std::lround(color_avg)));
  const double occ = (255.0 - color_avg) / 255.0;
  if (occ > m.occupied_thresh) return 100;
  if (occ < m.free_thresh) return 0;
  if (m.mode == MapMode::kTrinary || alpha < 1.0) return -1;
  const double ratio = (occ - m.free_thresh) / (m.occupied_thresh - m.free_thresh);
  return static_cast<int8_t>(1 + static_cast<int>(std::lround(98.0 * ratio)));
}

}  // namespace

MapMode ParseMapMode(const std::string& mode) {
  if (mode == "trinary") return MapMode::kTrinary;
  if (mode == "scale") return MapMode::kScale;
  if (mode == "raw") return MapMode::kRaw;
  throw std::invalid_argument("unknown map mode '" + mode + "' (trinary, scale, raw)");
}

const char* MapModeName(MapMode mode) {
  switch (mode) {
    case MapMode::kScale:
      return "scale";
    case MapMode::kRaw:
      return "raw";
    default:
      return "trinary";
  }
}

void ImageToGrid(const unsigned char* pixels, int width, int height, int channels,
                 const MapMetadata& metadata, OccupancyGrid* grid) {
  grid->width = width;
  grid->height = height;
  grid->data.assign(static_cast<size_t>(width) * height, -1);
  // As map_server: an alpha channel (2 or 4 channels) is not part of the colour average.
  const bool has_alpha = channels == 2 || channels == 4;
  const int colour_channels = has_alpha ? channels - 1 : channels;
  for (int row = 0; row < height; ++row) {
    const unsigned char* p = pixels + static_cast<size_t>(row) * width * channels;
    const int cy = height - 1 - row;
    for (int cx = 0; cx < width; ++cx, p += channels) {
      int sum = 0;
      for (int c = 0; c < colour_channels; ++c) sum += p[c];
      const double alpha = has_alpha ? p[channels - 1] / 255.0 : 1.0;
      grid->At(cx, cy) = CellFromPixel(static_cast<double>(sum) / colour_channels, alpha, metadata);
    }
  }
}

OccupancyGrid LoadMap(const std::string& yaml_path, MapMetadata* metadata_out) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(yaml_path);
  } catch (const YAML::BadFile&) {
    throw MapError(yaml_path + ": cannot open the map YAML file");
  } catch (const YAML::Exception& e) {
    throw MapError(yaml_path + ":" + std::to_string(e.mark.line + 1) +
                   ": YAML syntax error: " + e.msg);
  }
  if (!root.IsMap()) throw MapError(yaml_path + ": expected a map of map_server keys");
  const YamlKeys keys(root, yaml_path);

  MapMetadata m;
  OccupancyGrid grid;
  const std::string image = keys.Scalar<std::string>("image", "a file name");
  if (image.empty()) keys.Fail("image", "empty file name");
  m.image_path = image[0] == '/' ? image : Dirname(yaml_path) + "/" + image;

  grid.resolution_m = keys.Number("resolution");
  if (grid.resolution_m <= 0.0) keys.Fail("resolution", "must be > 0");

  const YAML::Node origin = keys.Required("origin");
  if (!origin.IsSequence() || origin.size() != 3) keys.Fail("origin", "expected [x, y, yaw]");
  double xyyaw[3];
  for (int i = 0; i < 3; ++i) {
    try {
      xyyaw[i] = origin[i].as<double>();
    } catch (const YAML::Exception&) {
      keys.Fail("origin", "element " + std::to_string(i) + " is not a number");
    }
    if (!std::isfinite(xyyaw[i]))
      keys.Fail("origin", "element " + std::to_string(i) + " is not finite");
  }
  grid.origin_x_m = xyyaw[0];
  grid.origin_y_m = xyyaw[1];
  grid.origin_yaw_rad = xyyaw[2];

  const YAML::Node negate = keys.Required("negate");
  if (!negate.IsScalar()) keys.Fail("negate", "expected 0 or 1");
  {
    const std::string s = negate.Scalar();
    if (s == "0" || s == "false" || s == "False") {
      m.negate = false;
    } else if (s == "1" || s == "true" || s == "True") {
      m.negate = true;
    } else {
      keys.Fail("negate", "expected 0 or 1, got '" + s + "'");
    }
  }
  m.occupied_thresh = keys.Number("occupied_thresh");
  if (m.occupied_thresh <= 0.0 || m.occupied_thresh > 1.0)
    keys.Fail("occupied_thresh", "must be in (0, 1]");
  m.free_thresh = keys.Number("free_thresh");
  if (m.free_thresh < 0.0 || m.free_thresh >= m.occupied_thresh) {
    keys.Fail("free_thresh", "must be in [0, occupied_thresh)");
  }
  if (keys.Has("mode")) {
    try {
      m.mode = ParseMapMode(keys.Scalar<std::string>("mode", "trinary, scale or raw"));
    } catch (const std::invalid_argument& e) {
      keys.Fail("mode", e.what());
    }
  }

  cv::Mat img;
  try {
    img = cv::imread(m.image_path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    img.release();
  }
  if (img.empty()) keys.Fail("image", "cannot load image '" + m.image_path + "'");
  if (img.depth() == CV_16U) img.convertTo(img, CV_8U, 1.0 / 257.0);
  if (img.depth() != CV_8U) keys.Fail("image", "'" + m.image_path + "' is not an 8-bit image");
  if (!img.isContinuous()) img = img.clone();
  // OpenCV orders colour channels BGR(A); the mean does not depend on the order.
  ImageToGrid(img.data, img.cols, img.rows, img.channels(), m, &grid);
  if (metadata_out) *metadata_out = m;
  return grid;
}

void SaveMap(const OccupancyGrid& grid, const std::string& yaml_path, MapMode mode,
             const std::string& image_name_in) {
  if (grid.width <= 0 || grid.height <= 0 ||
      grid.data.size() != static_cast<size_t>(grid.width) * grid.height) {
    throw MapError(yaml_path + ": cannot save an empty or inconsistent grid");
  }
  std::string image_name = image_name_in;
  if (image_name.empty()) {
    std::string stem = Basename(yaml_path);
    if (EndsWith(stem, ".yaml")) stem.resize(stem.size() - 5);
    image_name = stem + (mode == MapMode::kScale ? ".png" : ".pgm");
  }
  const bool png = EndsWith(image_name, ".png");
  if (!png && !EndsWith(image_name, ".pgm")) {
    throw MapError(yaml_path + ": image name '" + image_name + "' must end in .pgm or .png");
  }
  if (!png && mode == MapMode::kScale) {
    throw MapError(yaml_path + ": scale mode needs a PNG image (unknown cells are transparent)");
  }
  const int channels = mode == MapMode::kScale ? 4 : 1;
  std::vector<unsigned char> pixels(static_cast<size_t>(grid.width) * grid.height * channels);
  for (int row = 0; row < grid.height; ++row) {
    for (int cx = 0; cx < grid.width; ++cx) {
      const int v = grid.At(cx, grid.height - 1 - row);
      unsigned char* p = &pixels[(static_cast<size_t>(row) * grid.width + cx) * channels];
      if (mode == MapMode::kRaw) {
        p[0] = static_cast<unsigned char>(static_cast<int8_t>(v));
      } else if (mode == MapMode::kTrinary) {
        p[0] = v >= 65 ? 0 : (v >= 0 && v <= 25 ? 254 : 205);
      } else {
        const int c = v < 0 ? 205 : 255 - static_cast<int>(std::lround(2.55 * std::min(v, 100)));
        p[0] = p[1] = p[2] = static_cast<unsigned char>(c);
        p[3] = v < 0 ? 0 : 255;
      }
    }
  }
  std::string blob;
  if (png) {
    cv::Mat img(grid.height, grid.width, channels == 4 ? CV_8UC4 : CV_8UC1, pixels.data());
    std::vector<unsigned char> encoded;
    if (!cv::imencode(".png", img, encoded)) throw MapError(yaml_path + ": PNG encoding failed");
    blob.assign(encoded.begin(), encoded.end());
  } else {
    blob = "P5\n# CREATOR: monitor_map " + std::to_string(grid.resolution_m) + " m/pix\n" +
           std::to_string(grid.width) + " " + std::to_string(grid.height) + "\n255\n";
    blob.append(reinterpret_cast<const char*>(pixels.data()), pixels.size());
  }
  const double occ = mode == MapMode::kScale ? 0.99 : 0.65;
  const double free = mode == MapMode::kScale ? 0.01 : 0.196;
  std::ostringstream yaml;
  yaml.precision(10);
  yaml << "image: " << image_name << "\nresolution: " << grid.resolution_m << "\norigin: ["
       << grid.origin_x_m << ", " << grid.origin_y_m << ", " << grid.origin_yaw_rad
       << "]\nnegate: 0\noccupied_thresh: " << occ << "\nfree_thresh: " << free
       << "\nmode: " << MapModeName(mode) << "\n";
  try {
    monitor_common::WriteFileAtomically(Dirname(yaml_path) + "/" + image_name, blob);
    monitor_common::WriteFileAtomically(yaml_path, yaml.str());
  } catch (const std::exception& e) {
    throw MapError(e.what());
  }
}

}  // namespace monitor_map
