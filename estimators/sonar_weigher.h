// SPDX-License-Identifier: Apache-2.0
// The sonar's sensor update (Eq 5-3/5-4): each sample's weight times
// p(s | d, φ) of the sonar model (§5.4), with d and φ those of the same cone
// as the simulator's sonar, looked up in a table precomputed from the map
// (SonarConeTable). A sample whose sonar would lie inside a wall or outside
// the building (where the table has no cell) gets weight zero, the map's prior.
//
// Each block locates its samples' table entries a chunk at a time and
// prefetches them before reading any; the filter keeps the set in the
// table's cell order (row_key), so the update walks the table in memory order.
#pragma once

#include <memory>
#include <vector>

#include "estimators/free_space.h"
#include "estimators/map2d.h"
#include "estimators/mcl_settings.h"
#include "estimators/sample_weigher.h"
#include "estimators/sonar_cone_table.h"
#include "estimators/sonar_likelihood_row.h"
#include "estimators/sonar_model.h"

namespace driftlab {

class SonarWeigher final : public SampleWeigher {
 public:
  // `sonars_base` are the transducers' poses in base_link, in the readings'
  // index order. `with_moments`: the filter runs the consistency test, whose
  // tested samples need the log-likelihood's moments.
  SonarWeigher(const Map2D& map, const FreeSpace& free_space, const MclSettings& settings,
               std::vector<Pose2> sonars_base, bool with_moments);

  Weighing weigh_sonar(const SonarReading& reading, const WeighingSet& set) override;
  std::uint32_t row_count() const override { return cell_order_ ? cone_table_->row_count() : 0; }
  std::uint32_t row_key(double x_m, double y_m) const override { return cone_table_->row_key(x_m, y_m); }
  // Shared with the process's other filters on the same map.
  const SonarConeTable& cone_table() const { return *cone_table_; }

 private:
  struct ReadingGeometry;
  void weigh_block(std::size_t first, std::size_t last, const WeighingSet& set, const ReadingGeometry& reading,
                   WeighingSums* sums);

  std::vector<Pose2> sonars_base_;
  bool prefetch_, cell_order_;  // MclSettings' choices of memory access
  SonarModel sonar_model_;
  std::shared_ptr<const SonarConeTable> cone_table_;
  SonarLikelihoodRow likelihood_row_;
  std::vector<WeighingSums> block_sums_;
};

}  // namespace driftlab
