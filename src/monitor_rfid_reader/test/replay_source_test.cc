#include "monitor_rfid_reader/replay_source.h"

#include <gtest/gtest.h>

namespace monitor_rfid_reader {
namespace {

std::vector<TagRead> Reads() {
  std::vector<TagRead> reads;
  for (int i = 0; i < 10; ++i) {
    TagRead r;
    r.stamp_s = 100.0 + i * 0.01;  // 10 reads over 0.09 s
    r.epc = "AB" + std::to_string(10 + i);
    r.antenna_port = 1 + i % 4;
    r.frame_id = "antenna_" + std::to_string(r.antenna_port);
    reads.push_back(r);
  }
  return reads;
}

TEST(ReplaySourceTest, BatchesShiftedToTheStartAndScaledByRate) {
  ReplayOptions o;
  o.batch_period_s = 0.025;
  o.rate = 2.0;
  ReplaySource source(Reads(), o);
  source.Begin(5000.0);
  std::vector<TagRead> batch;
  double due = 0;
  std::vector<size_t> sizes;
  double last_stamp = 0;
  int count = 0;
  while (source.NextBatch(&batch, &due)) {
    sizes.push_back(batch.size());
    for (const auto& r : batch) {
      EXPECT_NEAR(r.stamp_s, 5000.0 + (100.0 + count * 0.01 - 100.0) / 2.0, 1e-9);
      EXPECT_LE(r.stamp_s, due + 1e-12);
      EXPECT_GE(r.stamp_s, last_stamp);
      last_stamp = r.stamp_s;
      ++count;
    }
  }
  EXPECT_EQ(count, 10);
  EXPECT_EQ(sizes, (std::vector<size_t>{3, 3, 3, 1}));
  EXPECT_EQ(source.published(), 10u);
}

TEST(ReplaySourceTest, CsvTimeAndLoop) {
  ReplayOptions o;
  o.use_csv_time = true;
  o.loop = true;
  o.batch_period_s = 0.1;
  ReplaySource source(Reads(), o);
  source.Begin(0.0);
  std::vector<TagRead> batch;
  double due = 0;
  ASSERT_TRUE(source.NextBatch(&batch, &due));
  ASSERT_EQ(batch.size(), 10u);
  EXPECT_DOUBLE_EQ(batch.front().stamp_s, 100.0);
  ASSERT_TRUE(source.NextBatch(&batch, &due));  // second pass, shifted by 0.09 + 0.1 s
  EXPECT_NEAR(batch.front().stamp_s, 100.19, 1e-9);
  EXPECT_EQ(source.passes(), 1);
}

}  // namespace
}  // namespace monitor_rfid_reader
