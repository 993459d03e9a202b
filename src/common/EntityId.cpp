#include "common/EntityId.h"

namespace galm {

std::string toString(EntityId id) {
  static const char* letters = "VEFR";
  if (!id.valid() || id.dim > 3) return "none";
  return std::string(1, letters[id.dim]) + std::to_string(id.tag);
}

}  // namespace galm
