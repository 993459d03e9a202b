#pragma once
/// \file BoundaryNames.h
/// The names and kinds solver formats give model faces (SU2 markers, OpenFOAM patches, CGNS boundary
/// conditions): one word each, unique. The CAD name where there is one, "face_<tag>"
/// otherwise; blanks and the formats' separators become '_', and a name given to several
/// faces gets the face tag appended after its first use.

#include <string>
#include <vector>

namespace galm::io {

/// What a boundary face is, for the formats that say it (CGNS's BC types, OpenFOAM's patch
/// types): the attribute file's `bc:` words, or none.
enum class BoundaryKind { None, Wall, Symmetry, Inflow, Outflow, Farfield };

/// The `bc:` word of a kind ("" for None).
const char* nameOf(BoundaryKind kind);

/// Names for model faces 0 .. count-1 from `faceNames` (by tag; missing or empty: face_<tag>).
std::vector<std::string> boundaryNames(const std::vector<std::string>& faceNames, int count);

}  // namespace galm::io
