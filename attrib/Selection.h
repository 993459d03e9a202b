#pragma once
/// \file Selection.h
/// Which model entities a rule of an attribute file applies to: all, ids (0-based, as
/// `galm attrib` prints them and the MSH physical groups carry them), name globs from the
/// CAD file (fnmatch), and boxes (entities whose bounding box lies inside).

#include <string>
#include <vector>

#include "attrib/Diagnostics.h"
#include "model/Model.h"

namespace galm::attrib {

/// One item of a selection.
struct SelectItem {
  /// What the item matches.
  enum class Kind {
    All,     ///< every entity of the dimension
    Id,      ///< one entity by its 0-based id
    Name,    ///< entities whose CAD name matches a glob pattern (fnmatch)
    Inside,  ///< entities whose bounding box lies inside a box
  };
  Kind kind = Kind::All;  ///< what the item matches
  int id = -1;            ///< the id (Kind::Id)
  std::string pattern;    ///< the glob (Kind::Name)
  model::Box box;         ///< the box (Kind::Inside)
  SourceMark mark;        ///< where the item was written
};

/// A selection: the union of its items.
struct Selection {
  std::vector<SelectItem> items;  ///< matched entities are the union of these
  SourceMark mark;                ///< where the selection was written
  /// Human-readable form, e.g. "all", "[3, 'wing*']", "inside [...]" (for reports).
  std::string describe() const;
};

/// The entities of dimension `dim` (1 edges, 2 faces, 3 regions) that `selection` matches,
/// sorted and unique. An id outside the model is an error in `diag` (located at the item).
std::vector<int> selectEntities(const Selection& selection, const model::Model& model, int dim,
                                Diagnostics& diag);

/// Word for a dimension in messages: "vertex", "edge", "face", "region".
const char* entityWord(int dim);

}  // namespace galm::attrib
