#include "attrib/Selection.h"

#include <fnmatch.h>

#include <algorithm>

namespace galm::attrib {

const char* entityWord(int dim) {
  static const char* words[] = {"vertex", "edge", "face", "region"};
  return dim >= 0 && dim < 4 ? words[dim] : "entity";
}

std::string Selection::describe() const {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) {
    const SelectItem& it = items[i];
    if (i) out += ", ";
    switch (it.kind) {
      case SelectItem::Kind::All: out += "all"; break;
      case SelectItem::Kind::Id: out += std::to_string(it.id); break;
      case SelectItem::Kind::Name: out += "'" + it.pattern + "'"; break;
      case SelectItem::Kind::Inside:
        out += "inside [" + formatNumber(it.box.lo.x()) + " " + formatNumber(it.box.lo.y()) + " " +
               formatNumber(it.box.lo.z()) + " " + formatNumber(it.box.hi.x()) + " " +
               formatNumber(it.box.hi.y()) + " " + formatNumber(it.box.hi.z()) + "]";
        break;
    }
  }
  return items.size() == 1 ? out : "[" + out + "]";
}

std::vector<int> selectEntities(const Selection& selection, const model::Model& model, int dim,
                                Diagnostics& diag) {
  const int n = model.count(dim);
  std::vector<char> chosen(n, 0);
  for (const SelectItem& it : selection.items) {
    switch (it.kind) {
      case SelectItem::Kind::All:
        std::fill(chosen.begin(), chosen.end(), 1);
        break;
      case SelectItem::Kind::Id:
        if (it.id < 0 || it.id >= n)
          diag.error(it.mark, std::string("no ") + entityWord(dim) + " " + std::to_string(it.id) +
                                  (n ? " (the model has " + std::string(entityWord(dim)) + "s 0.." +
                                           std::to_string(n - 1) + ")"
                                     : " (the model has none)"));
        else
          chosen[it.id] = 1;
        break;
      case SelectItem::Kind::Name:
        for (int e = 0; e < n; ++e) {
          const std::string& name = model.name(EntityId{dim, e});
          if (!name.empty() && fnmatch(it.pattern.c_str(), name.c_str(), 0) == 0) chosen[e] = 1;
        }
        break;
      case SelectItem::Kind::Inside:
        for (int e = 0; e < n; ++e) {
          model::Box b = model.boundingBox(EntityId{dim, e});
          if ((b.lo.array() >= it.box.lo.array()).all() && (b.hi.array() <= it.box.hi.array()).all())
            chosen[e] = 1;
        }
        break;
    }
  }
  std::vector<int> out;
  for (int e = 0; e < n; ++e)
    if (chosen[e]) out.push_back(e);
  return out;
}

}  // namespace galm::attrib
