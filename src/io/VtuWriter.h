#pragma once
/// \file VtuWriter.h
/// VTK XML unstructured grid (.vtu) output for ParaView: tets (and prisms/pyramids when
/// present) and the boundary triangles, with the model region and face ids as cell data.

#include <array>
#include <string>
#include <vector>

#include "mesh/Mesh.h"

namespace galm::io {

/// VTK wedge node k is galm prism vertex kPrismToVtkWedge[k]. galm's (0,1,2) has its
/// right-hand normal toward (3,4,5); vtkWedge's points away from (3,4,5) (its documented
/// convention, face table and triangulation), so both triangles are listed reversed. A
/// positive galm prism then has positive volume in VTK/ParaView. Tets and pyramids map
/// one to one.
inline constexpr std::array<int, 6> kPrismToVtkWedge = {0, 2, 1, 3, 5, 4};

/// How writeVtu stores the arrays: raw binary in an appended block (the default: what
/// ParaView reads fastest) or text.
enum class VtuEncoding { Binary, Ascii };

/// Writes `mesh` to `path` as VTU (VTK XML, version 1.0, UInt64 headers): points, the volume elements and every triangle
/// classified on a model face, with cell data "region" (model region tag, -1 for
/// triangles), "face" (model face tag, -1 for volume elements) and "dim". Writes to a
/// temporary file and renames it on success (common/AtomicFile.h).
/// With `layerOfTet` (by tet index, as the layer stage gives it), a further cell array
/// "layer" holds each tet's boundary layer index (0 at the wall; -1 for other cells), and
/// with `layerOfPrism` (by prism index: a hybrid mesh's prism cells) each prism's.
void writeVtu(const mesh::Mesh& mesh, const std::string& path,
              const std::vector<int>& layerOfTet = {}, const std::vector<int>& layerOfPrism = {},
              VtuEncoding encoding = VtuEncoding::Binary);

}  // namespace galm::io
