// Thin bodies rebuilt as stacked wedges between a reference wall and its projection: one
// region at a time, its plan committed only if it holds. The steps live in the files of
// their concepts (BodyRemesher.h).

#include "thin/ThinBodyRemesh.h"

#include "common/Check.h"
#include "common/Error.h"
#include "thin/BodyRemesher.h"

namespace galm::thin {

using mesh::Mesh;

BodyRemesher::BodyRemesher(Mesh& mesh, const model::Model& model, const OppositeSearch& search,
                           int n, const std::vector<double>& levels, bool otherSide,
                           const std::set<int>& rebuilt, const std::set<int>& layered,
                           bool scaleInvariant)
    : mesh_(mesh), model_(model), search_(search), n_(n), levels_(levels), closure_(model),
      otherSide_(otherSide), rebuilt_(rebuilt), layered_(layered), scaleInvariant_(scaleInvariant) {
  walls_.closure = &closure_;
}

BodyRemesh BodyRemesher::run(int region) {
  BodyRemesh out;
  out.region = region;
  region_ = region;
  // The entries that look into this region (a face between two regions has one per side).
  for (size_t i = 0; i < search_.vertices.size(); ++i) {
    const OppositeVertex& ov = search_.vertices[i];
    if (ov.region < 0 || ov.region == region) entriesOf_[ov.face].push_back(int(i));
  }
  // The plan may split reference edges and triangles (WallImprint, after a copy of the
  // mesh); a plan that fails leaves the mesh as it was.
  out.reason = plan(region, out);
  if (!out.reason.empty() && saved_) mesh_ = std::move(*saved_);
  if (out.reason.empty()) {
    if (!refill_.empty() && !saved_) saved_.emplace(mesh_);
    try {
      out.refilledTets = commit(region);
    } catch (const Error& e) {
      if (!saved_) throw;
      mesh_ = std::move(*saved_);
      out.reason = std::string("the neighbouring tets on the re-made side strips could not be filled again: ") + e.what();
      return out;
    }
    out.remeshed = true;
    out.columns = int(columns_.size());
    out.imprintSplits = imprinted_;
  }
  return out;
}

std::vector<BodyRemesh> remeshThinBodies(Mesh& mesh, const model::Model& model,
                                         const OppositeSearch& search, int through,
                                         const std::vector<double>& levels,
                                         const std::function<OppositeSearch()>& searchAgain,
                                         const std::set<int>& layered, bool scaleInvariant) {
  std::vector<BodyRemesh> out;
  std::set<int> rebuilt;
  std::optional<OppositeSearch> fresh;  // after a neighbour's tets were made again
  for (int r = 0; r < model.count(3); ++r) {
    const OppositeSearch& current = fresh ? *fresh : search;
    BodyRemesh first =
        BodyRemesher(mesh, model, current, through, levels, false, rebuilt, layered, scaleInvariant).run(r);
    // Where the walls' CAD faces differ too much for one side's imprint, the other side
    // may serve as the reference. (Not where the topology was made to match and only the
    // geometry failed: projecting the other way rarely unfolds what folds one way, and the
    // imprint costs as much again.)
    if (!first.remeshed && !first.opposite.empty() && !first.folded) {
      BodyRemesh second =
          BodyRemesher(mesh, model, current, through, levels, true, rebuilt, layered, scaleInvariant).run(r);
      if (second.remeshed)
        first = second;
      else
        first.reason += "; with the other wall as reference: " + second.reason;
    }
    if (first.remeshed) rebuilt.insert(r);
    // (A refill replaced vertices that the other regions' entries may name.)
    if (first.refilledTets > 0 && r + 1 < model.count(3)) {
      GALM_CHECK(bool(searchAgain), "thin bodies: a refill needs a new search");
      fresh = searchAgain();
    }
    out.push_back(first);
  }
  return out;
}

}  // namespace galm::thin
