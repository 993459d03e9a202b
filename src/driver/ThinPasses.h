#pragma once
/// \file ThinPasses.h
/// The passes for thin walls inside thick regions (issue 18), after the passes on the
/// model (internal to the driver): where the thickness requests leave deficient paths, the
/// model is meshed again with thin-wall layers (ThinWallLayers.h), and where paths are
/// still left, cut along model edges around its thin walls (ThinCut.h); the result with
/// the fewest deficient paths stays, the first pass's when neither is better.

#include <map>
#include <set>

#include "driver/Pipeline.h"

namespace galm::driver {

/// The faces each element count of the thickness requests names (a region request names
/// the faces bounding the region).
std::map<int, std::set<int>> thicknessFaces(const attrib::AttributeSet& attributes, const model::Model& model);

/// Deficient paths left by the thickness requests' passes of `result`.
int deficientPaths(const PipelineResult& result);

/// Meshes the thin walls of `result` (the passes on `model` with `options`) again, by
/// thin-wall layers or by cuts, and keeps what leaves the fewest deficient paths.
void meshThinWalls(const model::Model& model, const PipelineOptions& options, PipelineResult& result,
                   const Logger& log);

}  // namespace galm::driver
