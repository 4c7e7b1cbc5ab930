// Incremental vocabulary of binary (ORB, 256-bit) visual words and its inverted index.
//
// Words are created online: a descriptor whose nearest active word is farther than
// new_word_max_distance bits becomes a new word (its own descriptor is the word's centre; centres
// never move, so the words of stored keyframes stay valid). Nearest words are found approximately
// with locality-sensitive hashing: `tables` hash tables, each keyed by `bits` bit positions drawn
// at random (fixed seed) from the 256; a query probes its bucket in each table and compares the
// candidates by Hamming distance. Insertions and removals are O(tables).
//
// The inverted index maps each word to the documents (keyframes) that contain it and scores a
// query bag against every document sharing a word with it by tf-idf cosine similarity:
//   v_d(w) = tf_d(w) * idf(w), tf_d(w) = n_d(w) / n_d, idf(w) = log(N / N_w),
//   score(q, d) = <v_q, v_d> / (|v_q| |v_d|)   in [0, 1]
// with N the number of documents in the index and N_w those containing w. Document norms are
// refreshed when N has grown by 20 % since their last computation (idf drifts slowly).
// Not thread-safe.
#ifndef MONITOR_SLAM_VOCABULARY_H_
#define MONITOR_SLAM_VOCABULARY_H_

#include <array>
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace monitor_slam {

using Descriptor = std::array<uint64_t, 4>;  // 256 bits, ORB byte order

int HammingDistance(const Descriptor& a, const Descriptor& b);
Descriptor DescriptorFromBytes(const uint8_t* bytes32);

class BinaryVocabulary {
 public:
  BinaryVocabulary(int new_word_max_distance, int tables, int bits, uint32_t seed = 42);

  // Nearest active word within new_word_max_distance, or -1.
  int Find(const Descriptor& d) const;
  // Find(), or a new active word made of d.
  int FindOrAdd(const Descriptor& d);
  // Deactivated words are not returned by Find() until reactivated (their id stays reserved).
  void Deactivate(int word);
  void Reactivate(int word);
  bool active(int word) const { return active_[word]; }

  size_t num_words() const { return words_.size(); }
  size_t num_active_words() const { return num_active_; }

 private:
  uint32_t Key(int table, const Descriptor& d) const;

  int max_distance_;
  std::vector<std::vector<int>> table_bits_;
  std::vector<std::unordered_map<uint32_t, std::vector<int>>> tables_;
  std::vector<Descriptor> words_;
  std::vector<bool> active_;
  size_t num_active_ = 0;
};

// A keyframe's bag: word id -> count.
using Bag = std::unordered_map<int, int>;

class InvertedIndex {
 public:
  void Add(int document, const Bag& bag);
  void Remove(int document);
  bool Contains(int document) const { return documents_.count(document) > 0; }
  // Documents scored against `bag`, best first, at most max_results, with score >= min_score.
  std::vector<std::pair<int, double>> Query(const Bag& bag, size_t max_results,
                                            double min_score = 0.0) const;
  // Number of documents containing the word (0 when none).
  int DocumentFrequency(int word) const;
  size_t num_documents() const { return documents_.size(); }

 private:
  double Idf(int word) const;
  void RefreshNorms() const;

  struct Posting {
    int document;
    float tf;
  };
  std::unordered_map<int, std::vector<Posting>> postings_;
  std::unordered_map<int, Bag> documents_;
  mutable std::unordered_map<int, double> norms_;  // |v_d| at the idf of the last refresh
  mutable size_t norms_computed_at_ = 0;
};

}  // namespace monitor_slam

#endif  // MONITOR_SLAM_VOCABULARY_H_
