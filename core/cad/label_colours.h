// Colours for labelled points, e.g. inliers.ply coloured by pipe: label -1
// (no pipe) is mid grey, label k >= 0 gets palette entry k. The palette
// starts with 19 hand-picked colours that stay apart on screen (Kelly's
// list of maximum contrast, without white, black and grey),
// then continues with golden-angle hue steps, so any number of labels gets
// a colour and the same label always gets the same one.
#pragma once

#include <cstdint>
#include <span>

#include "core/cloud/point_cloud.h"
#include "core/common/error.h"

namespace asbuilt::cad {

inline constexpr Rgb16 kUnlabelledColour{0x8080, 0x8080, 0x8080};

// The colour of `label` (-1 or any negative: kUnlabelledColour).
Rgb16 LabelColour(int32_t label);

// Sets cloud.colors() from `labels` (one per point, -1 = none) and stores
// the labels in cloud.object_ids(), so a PLY written by io::WritePointCloud
// carries both. kInvalidArgument when the sizes differ or a label is < -1.
Status ColourByLabel(PointCloud& cloud, std::span<const int32_t> labels);

}  // namespace asbuilt::cad
