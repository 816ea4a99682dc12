#include "fathom/analysis/IsovaluePersistence.h"

#include <algorithm>
#include <cmath>

namespace fathom {

std::vector<PersistentIsovalue> persistentIsovalues(const std::vector<ScaleIsovalues>& scales, double tolerance) {
  struct Candidate {
    int scale, rank;
    double value;
  };
  std::vector<Candidate> candidates;
  for (int scale = 0; scale < int(scales.size()); ++scale)
    for (int rank = 0; rank < int(scales[size_t(scale)].peaks.size()); ++rank)
      candidates.push_back({scale, rank, scales[size_t(scale)].peaks[size_t(rank)].value});
  // Best ranks first, so each group is anchored on a strong peak.
  std::stable_sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) { return a.rank < b.rank; });

  std::vector<PersistentIsovalue> groups;
  std::vector<double> sums;
  for (const Candidate& candidate : candidates) {
    int best = -1;
    double bestDistance = tolerance;
    for (int group = 0; group < int(groups.size()); ++group) {
      if (groups[size_t(group)].rank[size_t(candidate.scale)]) continue;  // one peak per scale
      double distance = std::abs(groups[size_t(group)].value - candidate.value);
      if (distance <= bestDistance) {
        best = group;
        bestDistance = distance;
      }
    }
    if (best < 0) {
      PersistentIsovalue group;
      group.rank.assign(scales.size(), std::nullopt);
      groups.push_back(group);
      sums.push_back(0);
      best = int(groups.size()) - 1;
    }
    PersistentIsovalue& group = groups[size_t(best)];
    group.rank[size_t(candidate.scale)] = candidate.rank;
    group.scales += 1;
    sums[size_t(best)] += candidate.value;
    group.value = sums[size_t(best)] / group.scales;
  }
  auto bestRank = [](const PersistentIsovalue& group) {
    int best = 1 << 30;
    for (const auto& rank : group.rank)
      if (rank) best = std::min(best, *rank);
    return best;
  };
  std::stable_sort(groups.begin(), groups.end(), [&](const PersistentIsovalue& a, const PersistentIsovalue& b) {
    if (a.scales != b.scales) return a.scales > b.scales;
    return bestRank(a) < bestRank(b);
  });
  return groups;
}

}  // namespace fathom
