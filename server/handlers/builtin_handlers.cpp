#include "server/handlers/builtin_handlers.h"

#include <memory>

#include "server/handlers/fit_pipes_handler.h"
#include "server/handlers/preprocess_handler.h"

namespace asbuilt::handlers {

Status RegisterBuiltinHandlers(jobs::HandlerRegistry& registry) {
  // Only job types whose algorithms are in core; the others stay
  // unregistered, so their jobs fail with "no handler on this server".
  if (auto st = registry.Register(std::make_unique<PreprocessHandler>()); !st.ok()) return st;
  return registry.Register(std::make_unique<FitPipesHandler>());
}

}  // namespace asbuilt::handlers
