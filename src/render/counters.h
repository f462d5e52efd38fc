// What the kernel counts while it renders: distance-estimator evaluations by purpose (active
// lanes only), rays, non-finite samples and, for packet renderers, the lane slots offered.
#pragma once

#include <stdint.h>

#include "core/lanes.h"

namespace rm {

struct RayCounters {
  uint64_t primaryEvals;
  uint64_t shadowEvals;
  uint64_t normalEvals;
  uint64_t aoEvals;
  uint64_t bounceEvals;  // along reflected rays
  uint64_t primaryRays;
  uint64_t shadowRays;
  uint64_t bounceRays;  // reflected rays
  uint64_t nonFinite;   // samples whose raw result was NaN or infinite (then replaced by black)
  uint64_t laneSlots;   // packet renderers: lanes offered to all evaluations, active or not
  RM_HD uint64_t evaluations() const {
    return primaryEvals + shadowEvals + normalEvals + aoEvals + bounceEvals;
  }
  RM_HD void add(const RayCounters& o) {
    primaryEvals += o.primaryEvals;
    shadowEvals += o.shadowEvals;
    normalEvals += o.normalEvals;
    aoEvals += o.aoEvals;
    bounceEvals += o.bounceEvals;
    bounceRays += o.bounceRays;
    primaryRays += o.primaryRays;
    shadowRays += o.shadowRays;
    nonFinite += o.nonFinite;
    laneSlots += o.laneSlots;
  }
};

}  // namespace rm
