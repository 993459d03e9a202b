#pragma once
/// \file MeshingPass.h
/// One pass of the `galm mesh` pipeline (internal to the driver): the surface mesh with the
/// surface options in the result, the boundary layers the attributes ask for, the volume
/// fill, the thickness requests' refinement and the checks. The passes over a model (the
/// volume-accuracy refinement, the thin walls' passes) call it again with new options.

#include "driver/Pipeline.h"
#include "layers/LayerGrowth.h"

namespace galm::driver {

/// Runs one pass on `model` into `result` (whose `surface` options it uses). `thinWalls`:
/// the layer stacks of thin walls (ThinWallLayers.h), on face uses the attributes give no
/// layers. Throws Error(Meshing) naming the stage if a stage fails.
void runMeshingPass(const model::Model& model, const PipelineOptions& options, PipelineResult& result,
                    const Logger& log, const layers::LayerSpecSource& thinWalls = {});

/// The check stage of a pass, also run on a mesh changed after it (the splits along the
/// thin walls' paths): the mesh against the model (throws Error(Meshing) with the first
/// problems), and the largest dihedral angles in the layers and the fill, logged.
void checkStage(const model::Model& model, PipelineResult& result, const Logger& log);

}  // namespace galm::driver
