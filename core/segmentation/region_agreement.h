// How far two segmentations of the same points agree: each region of one is
// paired with the region of the other it overlaps most, when that choice is
// mutual. Used to compare AsBuilt's region growing with PCL's and with
// generated truth.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace asbuilt {

struct RegionAgreement {
  // Points in the intersection of mutually best-matching region pairs, over
  // the points labelled (>= 0) in either segmentation; 1 when both are empty.
  double agreement = 1.0;
  size_t regions_a = 0, regions_b = 0;
  size_t matched_regions = 0;    // mutual best pairs
  size_t identical_regions = 0;  // matched pairs with exactly the same points
};

// a and b: per-point labels (-1 = none), equally long (else agreement 0).
RegionAgreement CompareRegionLabels(std::span<const int32_t> a, std::span<const int32_t> b);

}  // namespace asbuilt
