#include "io/BoundaryNames.h"

#include <cctype>
#include <set>

namespace galm::io {

const char* nameOf(BoundaryKind kind) {
  switch (kind) {
    case BoundaryKind::None: return "";
    case BoundaryKind::Wall: return "wall";
    case BoundaryKind::Symmetry: return "symmetry";
    case BoundaryKind::Inflow: return "inflow";
    case BoundaryKind::Outflow: return "outflow";
    case BoundaryKind::Farfield: return "farfield";
  }
  return "";
}

std::vector<std::string> boundaryNames(const std::vector<std::string>& faceNames, int count) {
  std::vector<std::string> out;
  std::set<std::string> used;
  for (int tag = 0; tag < count; ++tag) {
    std::string name = size_t(tag) < faceNames.size() && !faceNames[size_t(tag)].empty() ? faceNames[size_t(tag)]
                                                                                          : "face_" + std::to_string(tag);
    for (char& c : name)
      if (std::isspace(static_cast<unsigned char>(c)) || std::string("=,;(){}\"'/\\").find(c) != std::string::npos)
        c = '_';
    if (!used.insert(name).second) {
      name += "_" + std::to_string(tag);
      used.insert(name);
    }
    out.push_back(name);
  }
  return out;
}

}  // namespace galm::io
