#include "monitor_map/map_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "test_util.h"

namespace monitor_map {
namespace {

// 4x2 image, top row first: black, white, mid grey (127), light grey (205); bottom row: 0, 64,
// 200, 255.
cv::Mat TestImage() {
  cv::Mat img(2, 4, CV_8UC1);
  const unsigned char v[8] = {0, 255, 127, 205, 0, 64, 200, 255};
  for (int i = 0; i < 8; ++i) img.data[i] = v[i];
  return img;
}

std::string Yaml(const std::string& image, const std::string& extra = "mode: trinary\n") {
  return "image: " + image +
         "\nresolution: 0.1\norigin: [1.0, -2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n"
         "free_thresh: 0.196\n" +
         extra;
}

class MapIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = MakeTempDir();
    cv::imwrite(dir_ + "/m.pgm", TestImage());
  }
  std::string dir_;
};

TEST_F(MapIoTest, TrinaryFlipsRowsAndThresholds) {
  WriteText(dir_ + "/m.yaml", Yaml("m.pgm"));
  MapMetadata meta;
  const OccupancyGrid g = LoadMap(dir_ + "/m.yaml", &meta);
  ASSERT_EQ(g.width, 4);
  ASSERT_EQ(g.height, 2);
  EXPECT_DOUBLE_EQ(g.resolution_m, 0.1);
  EXPECT_DOUBLE_EQ(g.origin_x_m, 1.0);
  EXPECT_DOUBLE_EQ(g.origin_y_m, -2.0);
  EXPECT_EQ(meta.image_path, dir_ + "/m.pgm");
  // Top image row is grid row 1.
  EXPECT_EQ(g.At(0, 1), 100);
  EXPECT_EQ(g.At(1, 1), 0);
  EXPECT_EQ(g.At(2, 1), -1);  // p = 0.50
  EXPECT_EQ(g.At(3, 1), -1);  // p = 0.196..: not below free_thresh
  EXPECT_EQ(g.At(0, 0), 100);
  EXPECT_EQ(g.At(1, 0), 100);  // p = 0.749
  EXPECT_EQ(g.At(2, 0), -1);   // p = 0.216
  EXPECT_EQ(g.At(3, 0), 0);
}

TEST_F(MapIoTest, ScaleAndRawAndNegate) {
  WriteText(dir_ + "/s.yaml", Yaml("m.pgm", "mode: scale\n"));
  const OccupancyGrid s = LoadMap(dir_ + "/s.yaml");
  const double p = (255.0 - 127.0) / 255.0;
  EXPECT_EQ(s.At(2, 1), 1 + static_cast<int>(std::lround(98 * (p - 0.196) / (0.65 - 0.196))));
  EXPECT_EQ(s.At(0, 1), 100);
  EXPECT_EQ(s.At(1, 1), 0);

  WriteText(dir_ + "/r.yaml", Yaml("m.pgm", "mode: raw\n"));
  const OccupancyGrid r = LoadMap(dir_ + "/r.yaml");
  EXPECT_EQ(r.At(2, 1), 127);
  EXPECT_EQ(r.At(1, 0), 64);
  EXPECT_EQ(r.At(1, 1), -1);  // 255 as int8

  WriteText(dir_ + "/n.yaml",
            "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 1\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const OccupancyGrid n = LoadMap(dir_ + "/n.yaml");
  EXPECT_EQ(n.At(0, 1), 0);    // black means free when negated
  EXPECT_EQ(n.At(1, 1), 100);  // white occupied
}

TEST_F(MapIoTest, PngWithAlphaAndColour) {
  cv::Mat img(1, 3, CV_8UC4);
  img.at<cv::Vec4b>(0, 0) = {0, 0, 0, 255};
  img.at<cv::Vec4b>(0, 1) = {127, 127, 127, 0};  // transparent: unknown in scale mode
  img.at<cv::Vec4b>(0, 2) = {127, 127, 127, 255};
  cv::imwrite(dir_ + "/c.png", img);
  WriteText(dir_ + "/c.yaml", Yaml("c.png", "mode: scale\n"));
  const OccupancyGrid g = LoadMap(dir_ + "/c.yaml");
  EXPECT_EQ(g.At(0, 0), 100);
  EXPECT_EQ(g.At(1, 0), -1);
  EXPECT_GT(g.At(2, 0), 0);
  EXPECT_LT(g.At(2, 0), 100);
}

TEST_F(MapIoTest, RoundTripEveryMode) {
  OccupancyGrid g(5, 3, 0.05, -1.5, 2.25, -1);
  g.At(0, 0) = 100;
  g.At(1, 0) = 0;
  g.At(2, 1) = 42;
  g.At(4, 2) = 100;
  for (MapMode mode : {MapMode::kTrinary, MapMode::kScale, MapMode::kRaw}) {
    const std::string yaml = dir_ + "/rt_" + MapModeName(mode) + ".yaml";
    SaveMap(g, yaml, mode);
    MapMetadata meta;
    const OccupancyGrid back = LoadMap(yaml, &meta);
    EXPECT_EQ(meta.mode, mode);
    ASSERT_EQ(back.width, 5);
    ASSERT_EQ(back.height, 3);
    EXPECT_NEAR(back.origin_x_m, -1.5, 1e-9);
    EXPECT_NEAR(back.origin_y_m, 2.25, 1e-9);
    EXPECT_EQ(back.At(0, 0), 100) << MapModeName(mode);
    EXPECT_EQ(back.At(1, 0), 0) << MapModeName(mode);
    EXPECT_EQ(back.At(3, 1), -1) << MapModeName(mode);
    if (mode == MapMode::kRaw) {
      EXPECT_EQ(back.data, g.data);
    }
    if (mode == MapMode::kScale) {
      EXPECT_NEAR(back.At(2, 1), 42, 1);
    }
    if (mode == MapMode::kTrinary) {
      EXPECT_EQ(back.At(2, 1), -1);
    }
  }
}

void ExpectError(const std::string& yaml_path, const std::string& needle) {
  try {
    LoadMap(yaml_path);
    ADD_FAILURE() << "no error for " << needle;
  } catch (const MapError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(needle), std::string::npos) << what;
    EXPECT_NE(what.find(yaml_path), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST_F(MapIoTest, EveryError) {
  ExpectError(dir_ + "/absent.yaml", "cannot open");
  WriteText(dir_ + "/syntax.yaml", "image: [unclosed\n");
  ExpectError(dir_ + "/syntax.yaml", "YAML syntax");
  const std::string full = Yaml("m.pgm");
  for (const char* key :
       {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"}) {
    std::string text;
    std::istringstream in(full);
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind(std::string(key) + ":", 0) != 0) text += line + "\n";
    }
    WriteText(dir_ + "/missing.yaml", text);
    ExpectError(dir_ + "/missing.yaml", std::string("key '") + key + "': missing");
  }
  auto with = [&](const std::string& key, const std::string& value) {
    std::string text;
    std::istringstream in(full);
    std::string line;
    while (std::getline(in, line)) {
      text += line.rfind(key + ":", 0) == 0 ? key + ": " + value + "\n" : line + "\n";
    }
    WriteText(dir_ + "/bad.yaml", text);
    return dir_ + "/bad.yaml";
  };
  ExpectError(with("resolution", "0"), "key 'resolution': must be > 0");
  ExpectError(with("resolution", "-0.05"), "key 'resolution': must be > 0");
  ExpectError(with("resolution", "abc"), "key 'resolution'");
  ExpectError(with("origin", "[1, 2]"), "key 'origin'");
  ExpectError(with("origin", "[1, x, 0]"), "key 'origin'");
  ExpectError(with("negate", "2"), "key 'negate'");
  ExpectError(with("occupied_thresh", "1.5"), "key 'occupied_thresh'");
  ExpectError(with("free_thresh", "0.7"), "key 'free_thresh'");
  ExpectError(with("mode", "fancy"), "key 'mode'");
  ExpectError(with("image", "nothere.pgm"), "key 'image': cannot load image");
  WriteText(dir_ + "/garbage.pgm", "not an image");
  ExpectError(with("image", "garbage.pgm"), "key 'image': cannot load image");
}

TEST(MapIoRealData, WillowMapLoads) {
  const std::string yaml = DataDir() + "/maps/willow-full-0.05.yaml";
  if (!FileExists(yaml)) GTEST_SKIP() << "no shared data at " << yaml << " (set MONITOR_DATA)";
  const OccupancyGrid g = LoadMap(yaml);
  EXPECT_EQ(g.width, 1165);
  EXPECT_EQ(g.height, 945);
  size_t occupied = 0, free = 0;
  for (int8_t v : g.data) {
    occupied += v == 100;
    free += v == 0;
  }
  EXPECT_GT(occupied, 1000u);
  EXPECT_GT(free, 10000u);
}

TEST(OccupancyGridTest, WorldCellConversions) {
  OccupancyGrid g(10, 20, 0.5, 1.0, 2.0);
  int cx, cy;
  ASSERT_TRUE(g.WorldToCell({1.26, 2.74}, &cx, &cy));
  EXPECT_EQ(cx, 0);
  EXPECT_EQ(cy, 1);
  EXPECT_FALSE(g.WorldToCell({0.9, 2.5}, &cx, &cy));
  EXPECT_TRUE(g.CellCenter(3, 4).isApprox(Eigen::Vector2d(2.75, 4.25)));
  g.origin_yaw_rad = M_PI / 2;
  const Eigen::Vector2d c = g.CellCenter(1, 0);  // grid x runs along map +y
  EXPECT_NEAR(c.x(), 1.0 - 0.25, 1e-12);
  EXPECT_NEAR(c.y(), 2.0 + 0.75, 1e-12);
  EXPECT_TRUE(g.WorldToGrid(c).isApprox(Eigen::Vector2d(1.5, 0.5)));
}

}  // namespace
}  // namespace monitor_map
