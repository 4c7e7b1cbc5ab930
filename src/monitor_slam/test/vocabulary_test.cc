#include "monitor_slam/vocabulary.h"

#include <random>

#include <gtest/gtest.h>

namespace monitor_slam {
namespace {

Descriptor Random(std::mt19937_64& rng) { return {rng(), rng(), rng(), rng()}; }

Descriptor FlipBits(Descriptor d, int n, std::mt19937_64& rng) {
  for (int k = 0; k < n; ++k) {
    const int bit = static_cast<int>(rng() % 256);
    d[bit / 64] ^= 1ull << (bit % 64);
  }
  return d;
}

TEST(VocabularyTest, HammingDistance) {
  Descriptor a{0, 0, 0, 0}, b{1, 3, 0, ~0ull};
  EXPECT_EQ(HammingDistance(a, a), 0);
  EXPECT_EQ(HammingDistance(a, b), 1 + 2 + 64);
}

TEST(VocabularyTest, NearDescriptorsShareAWordFarOnesDoNot) {
  std::mt19937_64 rng(1);
  BinaryVocabulary vocabulary(30, 8, 12);
  std::vector<Descriptor> centres;
  std::vector<int> words;
  for (int i = 0; i < 200; ++i) {
    centres.push_back(Random(rng));
    words.push_back(vocabulary.FindOrAdd(centres.back()));
  }
  EXPECT_EQ(vocabulary.num_words(), 200u);  // random descriptors are ~128 bits apart
  int found = 0;
  for (int i = 0; i < 200; ++i) {
    const int w = vocabulary.Find(FlipBits(centres[i], 5, rng));
    EXPECT_TRUE(w == -1 || w == words[i]);  // approximate: may miss, never the wrong word
    found += w == words[i];
  }
  EXPECT_GE(found, 180);  // 8 tables of 12 bits find a 5-bit neighbour almost always
  EXPECT_EQ(vocabulary.Find(Random(rng)), -1);
  vocabulary.Deactivate(words[3]);
  EXPECT_EQ(vocabulary.Find(centres[3]), -1);
  EXPECT_EQ(vocabulary.num_active_words(), 199u);
  vocabulary.Reactivate(words[3]);
  EXPECT_EQ(vocabulary.Find(centres[3]), words[3]);
}

TEST(InvertedIndexTest, IdenticalBagScoresOneAndRareWordsWeighMore) {
  InvertedIndex index;
  // Word 0 is everywhere (idf 0), words 1 and 2 are in one document each.
  index.Add(10, Bag{{0, 5}, {1, 5}});
  index.Add(11, Bag{{0, 5}, {2, 5}});
  index.Add(12, Bag{{0, 5}, {3, 1}, {4, 1}});
  index.Add(13, Bag{{0, 5}, {3, 1}, {5, 1}});
  auto r = index.Query(Bag{{0, 5}, {1, 5}}, 10);
  ASSERT_FALSE(r.empty());
  EXPECT_EQ(r[0].first, 10);
  EXPECT_NEAR(r[0].second, 1.0, 1e-9);
  EXPECT_EQ(r.size(), 1u);  // sharing only the ubiquitous word scores 0: not returned
  // Query sharing word 3 (in 2 documents) with 12 and 13, and word 4 (in 1) with 12 only.
  r = index.Query(Bag{{3, 1}, {4, 1}}, 10);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].first, 12);
  EXPECT_EQ(r[1].first, 13);
  EXPECT_GT(r[0].second, r[1].second);
  // Unknown words lower the score (they count in the query norm).
  const double with_unknown = index.Query(Bag{{1, 5}, {99, 5}}, 10).at(0).second;
  const double without = index.Query(Bag{{1, 5}}, 10).at(0).second;
  EXPECT_LT(with_unknown, without);
  // Removal.
  index.Remove(10);
  EXPECT_TRUE(index.Query(Bag{{1, 5}}, 10).empty());
  EXPECT_EQ(index.DocumentFrequency(1), 0);
  EXPECT_EQ(index.num_documents(), 3u);
  // Best-first order and max_results / min_score.
  EXPECT_EQ(index.Query(Bag{{3, 1}, {4, 1}}, 1).size(), 1u);
  EXPECT_TRUE(index.Query(Bag{{3, 1}, {4, 1}}, 10, 0.99).empty());
}

}  // namespace
}  // namespace monitor_slam
