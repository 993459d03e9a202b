#pragma once
/// \file LayerBuild.h
/// Phase 2 of the layer stage (after every check of phase 1 has passed, LayerGrowth.cpp):
/// the growth curves become mesh vertices, every cell its tets from its template
/// (LayerCells.h), the faces without layers take the layers' footprint (7.6), and the
/// faces left on top of the layers are collected for the volume fill.

#include <vector>

#include "layers/FaceRetriangulation.h"
#include "layers/LayerConstructs.h"
#include "layers/LayerGrowth.h"

namespace galm::layers {

/// Adds the node vertices and the layer tets of `result.curves` over `triangles` to `mesh`,
/// carries out the face plans, and fills result.nodeVertices, footprint, prisms,
/// layerCells, layerTets, layerOfTet, prismCells, exposed and the transition counts.
void buildLayerMesh(mesh::Mesh& mesh, const model::Model& model,
                    const std::vector<CurveTriangle>& triangles,
                    const std::vector<UseColumn>& columns, const RetriangulationPlans& plans,
                    LayerResult& result);

}  // namespace galm::layers
