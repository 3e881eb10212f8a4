#include "server/handlers/builtin_handlers.h"

#include <memory>

#include "server/handlers/preprocess_handler.h"

namespace asbuilt::handlers {

Status RegisterBuiltinHandlers(jobs::HandlerRegistry& registry) {
  // Only job types whose algorithms are in core; the others stay
  // unregistered, so their jobs fail with "no handler on this server".
  return registry.Register(std::make_unique<PreprocessHandler>());
}

}  // namespace asbuilt::handlers
