#include "monitor_slam/vocabulary.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

namespace monitor_slam {

namespace {

// The hot loop of the vocabulary: with the CPU's popcount instruction when it has one (runtime
// dispatch: the Debian baseline x86-64 does not assume it; the builtin alone is a library call).
template <class Candidates>
inline void NearestOf(const Candidates& candidates, const std::vector<Descriptor>& words,
                      const Descriptor& d, int* best, int* best_distance) {
  for (int w : candidates) {
    const Descriptor& c = words[w];
    const int dist = __builtin_popcountll(d[0] ^ c[0]) + __builtin_popcountll(d[1] ^ c[1]) +
                     __builtin_popcountll(d[2] ^ c[2]) + __builtin_popcountll(d[3] ^ c[3]);
    if (dist < *best_distance) {
      *best_distance = dist;
      *best = w;
    }
  }
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
__attribute__((target("popcnt"))) void NearestOfPopcnt(const std::vector<int>& candidates,
                                                       const std::vector<Descriptor>& words,
                                                       const Descriptor& d, int* best,
                                                       int* best_distance) {
  NearestOf(candidates, words, d, best, best_distance);
}
const bool kHasPopcnt = __builtin_cpu_supports("popcnt");
#else
void NearestOfPopcnt(const std::vector<int>& candidates, const std::vector<Descriptor>& words,
                     const Descriptor& d, int* best, int* best_distance) {
  NearestOf(candidates, words, d, best, best_distance);
}
const bool kHasPopcnt = false;
#endif

}  // namespace

int HammingDistance(const Descriptor& a, const Descriptor& b) {
  return __builtin_popcountll(a[0] ^ b[0]) + __builtin_popcountll(a[1] ^ b[1]) +
         __builtin_popcountll(a[2] ^ b[2]) + __builtin_popcountll(a[3] ^ b[3]);
}

Descriptor DescriptorFromBytes(const uint8_t* bytes32) {
  Descriptor d;
  std::memcpy(d.data(), bytes32, 32);
  return d;
}

BinaryVocabulary::BinaryVocabulary(int new_word_max_distance, int tables, int bits, uint32_t seed)
    : max_distance_(new_word_max_distance), tables_(tables) {
  std::mt19937 rng(seed);
  std::vector<int> all(256);
  for (int i = 0; i < 256; ++i) all[i] = i;
  for (int t = 0; t < tables; ++t) {
    std::shuffle(all.begin(), all.end(), rng);
    table_bits_.emplace_back(all.begin(), all.begin() + bits);
  }
}

uint32_t BinaryVocabulary::Key(int table, const Descriptor& d) const {
  uint32_t key = 0;
  for (int bit : table_bits_[table]) key = (key << 1) | ((d[bit >> 6] >> (bit & 63)) & 1u);
  return key;
}

int BinaryVocabulary::Find(const Descriptor& d) const {
  int best = -1, best_distance = max_distance_ + 1;
  for (size_t t = 0; t < tables_.size(); ++t) {
    const auto it = tables_[t].find(Key(static_cast<int>(t), d));
    if (it == tables_[t].end()) continue;
    if (kHasPopcnt) {
      NearestOfPopcnt(it->second, words_, d, &best, &best_distance);
    } else {
      NearestOf(it->second, words_, d, &best, &best_distance);
    }
  }
  return best;
}

int BinaryVocabulary::FindOrAdd(const Descriptor& d) {
  const int found = Find(d);
  if (found >= 0) return found;
  const int id = static_cast<int>(words_.size());
  words_.push_back(d);
  active_.push_back(false);
  Reactivate(id);
  return id;
}

void BinaryVocabulary::Deactivate(int word) {
  if (!active_[word]) return;
  for (size_t t = 0; t < tables_.size(); ++t) {
    auto it = tables_[t].find(Key(static_cast<int>(t), words_[word]));
    auto& bucket = it->second;
    bucket.erase(std::find(bucket.begin(), bucket.end(), word));
    if (bucket.empty()) tables_[t].erase(it);
  }
  active_[word] = false;
  --num_active_;
}

void BinaryVocabulary::Reactivate(int word) {
  if (active_[word]) return;
  for (size_t t = 0; t < tables_.size(); ++t) {
    tables_[t][Key(static_cast<int>(t), words_[word])].push_back(word);
  }
  active_[word] = true;
  ++num_active_;
}

void InvertedIndex::Add(int document, const Bag& bag) {
  Remove(document);
  int total = 0;
  for (const auto& kv : bag) total += kv.second;
  if (total == 0) total = 1;
  for (const auto& [word, count] : bag) {
    postings_[word].push_back({document, static_cast<float>(count) / total});
  }
  documents_[document] = bag;
  double norm2 = 0.0;
  for (const auto& [word, count] : bag) {
    const double v = static_cast<double>(count) / total * Idf(word);
    norm2 += v * v;
  }
  norms_[document] = std::sqrt(norm2);
}

void InvertedIndex::Remove(int document) {
  const auto it = documents_.find(document);
  if (it == documents_.end()) return;
  for (const auto& kv : it->second) {
    auto p = postings_.find(kv.first);
    auto& list = p->second;
    list.erase(std::remove_if(list.begin(), list.end(),
                              [&](const Posting& x) { return x.document == document; }),
               list.end());
    if (list.empty()) postings_.erase(p);
  }
  documents_.erase(it);
  norms_.erase(document);
}

int InvertedIndex::DocumentFrequency(int word) const {
  const auto it = postings_.find(word);
  return it == postings_.end() ? 0 : static_cast<int>(it->second.size());
}

double InvertedIndex::Idf(int word) const {
  const int df = DocumentFrequency(word);
  if (df == 0 || documents_.empty()) return 0.0;
  return std::log(static_cast<double>(documents_.size()) / df);
}

void InvertedIndex::RefreshNorms() const {
  for (const auto& [document, bag] : documents_) {
    int total = 0;
    for (const auto& kv : bag) total += kv.second;
    double norm2 = 0.0;
    for (const auto& [word, count] : bag) {
      const double v = static_cast<double>(count) / std::max(total, 1) * Idf(word);
      norm2 += v * v;
    }
    norms_[document] = std::sqrt(norm2);
  }
  norms_computed_at_ = documents_.size();
}

std::vector<std::pair<int, double>> InvertedIndex::Query(const Bag& bag, size_t max_results,
                                                         double min_score) const {
  std::vector<std::pair<int, double>> out;
  if (documents_.empty() || bag.empty()) return out;
  if (documents_.size() > norms_computed_at_ + norms_computed_at_ / 5 ||
      documents_.size() < norms_computed_at_ * 4 / 5) {
    RefreshNorms();
  }
  int total = 0;
  for (const auto& kv : bag) total += kv.second;
  std::unordered_map<int, double> dot;
  double query_norm2 = 0.0;
  for (const auto& [word, count] : bag) {
    const auto it = postings_.find(word);
    if (it == postings_.end()) continue;
    const double idf = std::log(static_cast<double>(documents_.size()) / it->second.size());
    const double q = static_cast<double>(count) / total * idf;
    query_norm2 += q * q;
    if (idf <= 0.0) continue;
    for (const Posting& p : it->second) dot[p.document] += q * p.tf * idf;
  }
  // Words the index has never seen carry the largest idf (as if in one document out of N + 1).
  for (const auto& [word, count] : bag) {
    if (postings_.count(word)) continue;
    const double q = static_cast<double>(count) / total * std::log(documents_.size() + 1.0);
    query_norm2 += q * q;
  }
  const double query_norm = std::sqrt(query_norm2);
  if (query_norm <= 0.0) return out;
  for (const auto& [document, d] : dot) {
    const double norm = norms_.at(document);
    if (norm <= 0.0) continue;
    const double score = std::min(1.0, d / (query_norm * norm));
    if (score >= min_score) out.emplace_back(document, score);
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a.second != b.second ? a.second > b.second : a.first < b.first;
  });
  if (out.size() > max_results) out.resize(max_results);
  return out;
}

}  // namespace monitor_slam
