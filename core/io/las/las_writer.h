// Writing a LAS file for a given plan. WriteLas (las_format.h) plans from
// the cloud (las_write_plan.h); tests and tools that need a particular
// point format / version pair (format 0 in LAS 1.4, ...) call this directly.
// Fields the planned format has no place for are not written.
#pragma once

#include <string>

#include "core/io/base/read_options.h"
#include "core/io/las/las_write_plan.h"

namespace asbuilt::io::las {

// kInvalidArgument for an empty/invalid cloud or a plan whose format the
// version does not define; kIoError when the OS refuses; kCancelled.
Status WriteLasWithPlan(const std::string& path, const PointCloud& cloud, const LasWritePlan& plan,
                        const WriteOptions& options = {});

}  // namespace asbuilt::io::las
