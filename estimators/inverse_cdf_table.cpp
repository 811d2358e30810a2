// SPDX-License-Identifier: Apache-2.0
#include "estimators/inverse_cdf_table.h"

#include <algorithm>
#include <stdexcept>

#include "estimators/statistics.h"

namespace driftlab {

NormalInverseCdfTable::NormalInverseCdfTable(std::size_t entries, double z_limit) {
  if (entries < 2 || !(z_limit > 0.0)) throw std::invalid_argument("the table needs >= 2 entries and z_limit > 0");
  for (std::size_t i = 0; i < entries; ++i) {
    const double z = -z_limit + 2.0 * z_limit * static_cast<double>(i) / static_cast<double>(entries - 1);
    z_.push_back(z);
    p_.push_back(normal_cdf(z));  // Eq 3-10
  }
}

double NormalInverseCdfTable::inverse(double a) const {
  if (a <= p_.front()) return z_.front();
  if (a >= p_.back()) return z_.back();
  // Bisection for p_[i] <= a < p_[i+1].
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(p_.begin(), p_.end(), a) - p_.begin()) - 1;
  const double fraction = (a - p_[i]) / (p_[i + 1] - p_[i]);
  return z_[i] + fraction * (z_[i + 1] - z_[i]);
}

}  // namespace driftlab
