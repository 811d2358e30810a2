// SPDX-License-Identifier: Apache-2.0
#include "estimators/sample_clusters.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace driftlab {

namespace {

constexpr std::int64_t kCellOffset = std::int64_t{1} << 23;

std::uint64_t mix(std::uint64_t key) {  // splitmix64's finalizer, for the table's slots
  key = (key ^ (key >> 30)) * 0xBF58476D1CE4E5B9ULL;
  key = (key ^ (key >> 27)) * 0x94D049BB133111EBULL;
  return key ^ (key >> 31);
}

std::uint64_t pack(std::int64_t ix, std::int64_t iy, std::int64_t ih) {
  return (static_cast<std::uint64_t>(ix & 0xFFFFFF) << 40) | (static_cast<std::uint64_t>(iy & 0xFFFFFF) << 16) |
         static_cast<std::uint64_t>(ih & 0xFFFF);
}

}  // namespace

int PoseBins::heading_bins() const {
  return std::max(1, static_cast<int>(std::lround(2.0 * M_PI / heading_rad)));
}

std::uint64_t PoseBins::key(const Pose2& pose) const {
  const auto ix = static_cast<std::int64_t>(std::floor(pose.x_m / cell_m)) + kCellOffset;
  const auto iy = static_cast<std::int64_t>(std::floor(pose.y_m / cell_m)) + kCellOffset;
  const int h = heading_bins();
  auto ih = static_cast<std::int64_t>(std::floor((wrap_angle(pose.theta_rad) + M_PI) / (2.0 * M_PI) * h));
  ih = std::clamp<std::int64_t>(ih, 0, h - 1);
  return pack(ix, iy, ih);
}

BinCounter::BinCounter(const PoseBins& bins, std::size_t expected_poses) : bins_(bins) {
  std::size_t size = 16;
  while (size < 2 * expected_poses) size *= 2;
  slots_.assign(size, kEmpty);
}

bool BinCounter::add(const Pose2& pose) {
  if (2 * (occupied_ + 1) > slots_.size()) {  // keep the table at most half full
    std::vector<std::uint64_t> old(slots_.size() * 2, kEmpty);
    old.swap(slots_);
    for (const std::uint64_t key : old) {
      if (key == kEmpty) continue;
      std::size_t slot = mix(key) & (slots_.size() - 1);
      while (slots_[slot] != kEmpty) slot = (slot + 1) & (slots_.size() - 1);
      slots_[slot] = key;
    }
  }
  const std::uint64_t key = bins_.key(pose);
  std::size_t slot = mix(key) & (slots_.size() - 1);
  while (slots_[slot] != kEmpty) {
    if (slots_[slot] == key) return false;
    slot = (slot + 1) & (slots_.size() - 1);
  }
  slots_[slot] = key;
  ++occupied_;
  return true;
}

// Long: bins, their 26-neighbour components and each component's weighted
// moments in one pass over the set, as AMCL clusters.
std::vector<SampleCluster> cluster_samples(const SampleSet& set, const PoseBins& bins) {
  const std::size_t n = set.size();
  // Each sample's bin, numbered in the order bins are first met.
  std::unordered_map<std::uint64_t, std::uint32_t> bin_of_key;
  bin_of_key.reserve(2 * n);
  std::vector<std::uint64_t> keys;
  std::vector<std::uint32_t> bin_of_sample(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t key = bins.key(set.poses()[i]);
    const auto [it, added] = bin_of_key.emplace(key, static_cast<std::uint32_t>(keys.size()));
    if (added) keys.push_back(key);
    bin_of_sample[i] = it->second;
  }
  // Union-find over touching bins (θ wraps; x and y do not).
  std::vector<std::uint32_t> parent(keys.size());
  std::iota(parent.begin(), parent.end(), 0u);
  auto root = [&](std::uint32_t b) {
    while (parent[b] != b) b = parent[b] = parent[parent[b]];
    return b;
  };
  const std::int64_t headings = bins.heading_bins();
  for (std::uint32_t b = 0; b < keys.size(); ++b) {
    const std::int64_t ix = static_cast<std::int64_t>(keys[b] >> 40), iy = static_cast<std::int64_t>((keys[b] >> 16) & 0xFFFFFF);
    const std::int64_t ih = static_cast<std::int64_t>(keys[b] & 0xFFFF);
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dh = -1; dh <= 1; ++dh) {
          if (dx == 0 && dy == 0 && dh == 0) continue;
          const std::int64_t h = ((ih + dh) % headings + headings) % headings;
          const auto it = bin_of_key.find(pack(ix + dx, iy + dy, h));
          if (it == bin_of_key.end()) continue;
          const std::uint32_t a = root(b), c = root(it->second);
          if (a != c) parent[std::max(a, c)] = std::min(a, c);
        }
      }
    }
  }
  // Clusters numbered by their first sample; weights, then means, then covariances.
  std::vector<std::int32_t> cluster_of_root(keys.size(), -1);
  std::vector<std::uint32_t> cluster_of_sample(n);
  std::vector<SampleCluster> clusters;
  std::vector<double> sin_sum, cos_sum;
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t r = root(bin_of_sample[i]);
    if (cluster_of_root[r] < 0) {
      cluster_of_root[r] = static_cast<std::int32_t>(clusters.size());
      clusters.emplace_back();
      sin_sum.push_back(0.0), cos_sum.push_back(0.0);
    }
    const auto c = static_cast<std::uint32_t>(cluster_of_root[r]);
    cluster_of_sample[i] = c;
    const double w = set.weights()[i];
    const Pose2& p = set.poses()[i];
    SampleCluster& cluster = clusters[c];
    cluster.weight += w, cluster.mean.x_m += w * p.x_m, cluster.mean.y_m += w * p.y_m;
    sin_sum[c] += w * std::sin(p.theta_rad), cos_sum[c] += w * std::cos(p.theta_rad);
    ++cluster.samples;
    total += w;
  }
  std::vector<double> weight_sq(clusters.size(), 0.0);
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    SampleCluster& cluster = clusters[c];
    if (cluster.weight > 0.0) cluster.mean.x_m /= cluster.weight, cluster.mean.y_m /= cluster.weight;
    cluster.mean.theta_rad = std::atan2(sin_sum[c], cos_sum[c]);
  }
  for (std::size_t i = 0; i < n; ++i) {
    SampleCluster& cluster = clusters[cluster_of_sample[i]];
    const double w = set.weights()[i];
    const Pose2& p = set.poses()[i];
    const Eigen::Vector3d d(p.x_m - cluster.mean.x_m, p.y_m - cluster.mean.y_m, wrap_angle(p.theta_rad - cluster.mean.theta_rad));
    const Eigen::Matrix3d outer = d * d.transpose();
    cluster.covariance += w * outer;
    weight_sq[cluster_of_sample[i]] += w * w;
  }
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    SampleCluster& cluster = clusters[c];
    // The unbiased divisor of SampleSet::covariance_about, within the cluster.
    const double divisor = cluster.weight > 0.0 ? (cluster.weight * cluster.weight - weight_sq[c]) / cluster.weight : 0.0;
    if (divisor > 0.0) {
      cluster.covariance /= divisor;
    } else if (cluster.weight > 0.0) {
      cluster.covariance /= cluster.weight;
    }
    cluster.weight = total > 0.0 ? cluster.weight / total : 0.0;
  }
  std::stable_sort(clusters.begin(), clusters.end(), [](const SampleCluster& a, const SampleCluster& b) { return a.weight > b.weight; });
  return clusters;
}

}  // namespace driftlab
