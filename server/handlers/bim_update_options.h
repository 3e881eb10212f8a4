// BimUpdateParams (job_params.proto) -> the core pipeline's options, with
// the proto's "0 = default" rules applied (ranges are job_validation's
// business; the core checks its own again).
#pragma once

#include "core/bim_update/bim_update_pipeline.h"

namespace asbuilt::v1 {
class BimUpdateParams;
}

namespace asbuilt::handlers {

bim::BimUpdateOptions BimUpdateOptionsFrom(const v1::BimUpdateParams& params, int threads);

}  // namespace asbuilt::handlers
