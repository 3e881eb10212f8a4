#include "server/handlers/builtin_handlers.h"

#include <memory>
#include <vector>

#include "server/handlers/bim_update_handler.h"
#include "server/handlers/fit_pipes_handler.h"
#include "server/handlers/measure_handler.h"
#include "server/handlers/preprocess_handler.h"
#include "server/handlers/segment_handler.h"
#include "server/handlers/reconstruct_handler.h"

namespace asbuilt::handlers {

Status RegisterBuiltinHandlers(jobs::HandlerRegistry& registry) {
  // Only job types whose algorithms are in core; the others stay
  // unregistered, so their jobs fail with "no handler on this server".
  std::vector<std::unique_ptr<jobs::JobHandler>> handlers;
  handlers.push_back(std::make_unique<PreprocessHandler>());
  handlers.push_back(std::make_unique<FitPipesHandler>());
  handlers.push_back(std::make_unique<MeasureHandler>());
  handlers.push_back(std::make_unique<SegmentHandler>());
  handlers.push_back(std::make_unique<ReconstructHandler>());
  handlers.push_back(std::make_unique<BimUpdateHandler>());
  for (auto& handler : handlers) {
    if (auto st = registry.Register(std::move(handler)); !st.ok()) return st;
  }
  return Status::Ok();
}

}  // namespace asbuilt::handlers
