#include "driver/Pipeline.h"

#include <set>

#include "common/Error.h"
#include "mesh/Verify.h"

namespace galm::driver {

volume::FaceRegions faceRegionsOf(const model::Model& model) {
  volume::FaceRegions regions(model.count(2));
  for (int f = 0; f < model.count(2); ++f)
    for (int s = 0; s < 2; ++s) {
      auto r = model.regionOf(FaceUse{f, s == 0 ? -1 : +1});
      regions[f][s] = r ? *r : -1;
    }
  return regions;
}

std::vector<std::string> checkAgainstModel(const mesh::Mesh& m, const model::Model& model) {
  std::vector<std::string> problems;
  mesh::VerifyReport report = mesh::verify(m);
  problems = report.problems;
  const auto regions = faceRegionsOf(model);
  std::vector<int> trianglesOnFace(model.count(2), 0);
  std::vector<int> tetsInRegion(model.count(3), 0);
  for (mesh::Entity r : m.entities(3)) {
    EntityId on = m.classification(r);
    if (on.dim == 3 && on.tag < model.count(3)) ++tetsInRegion[on.tag];
  }
  const bool volumeMesh = m.countDim(3) > 0;
  auto add = [&](std::string p) {
    if (problems.size() < 50) problems.push_back(std::move(p));
  };
  for (mesh::Entity t : m.entities(2)) {
    EntityId on = m.classification(t);
    if (on.dim != 2) {
      if (volumeMesh && m.up(t).size() != 2) add("an interior face has " + std::to_string(m.up(t).size()) + " tets");
      continue;
    }
    ++trianglesOnFace[on.tag];
    if (!volumeMesh) continue;
    std::multiset<int> want, got;
    for (int s = 0; s < 2; ++s)
      if (regions[on.tag][s] >= 0) want.insert(regions[on.tag][s]);
    for (mesh::Entity r : m.up(t)) got.insert(m.classification(r).tag);
    if (want != got)
      add("a triangle on model face " + std::to_string(on.tag) + " has " +
          std::to_string(got.size()) + " tets in the wrong regions (expected " +
          std::to_string(want.size()) + ")");
  }
  for (int f = 0; f < model.count(2); ++f)
    if (trianglesOnFace[f] == 0) add("model face " + std::to_string(f) + " has no triangles");
  if (volumeMesh)
    for (int r = 0; r < model.count(3); ++r)
      if (tetsInRegion[r] == 0) add("model region " + std::to_string(r) + " has no tets");
  return problems;
}

PipelineResult runPipeline(const model::Model& model, const PipelineOptions& options,
                           const Logger& log) {
  PipelineResult result;
  {
    StageTimer timer(log, "surface");
    result.mesh = surface::meshSurface(model, options.surface, log);
    result.times.surface = timer.done(std::to_string(result.mesh.count(mesh::Topo::Vertex)) +
                                      " vertices, " +
                                      std::to_string(result.mesh.count(mesh::Topo::Triangle)) +
                                      " triangles");
  }
  if (options.fillVolume) {
    StageTimer timer(log, "volume");
    const int before = result.mesh.count(mesh::Topo::Vertex);
    volume::fillVolume(result.mesh, faceRegionsOf(model), options.volume, log);
    result.times.volume = timer.done(
        std::to_string(result.mesh.count(mesh::Topo::Tet)) + " tets, " +
        std::to_string(result.mesh.count(mesh::Topo::Vertex) - before) + " interior vertices");
  }
  {
    StageTimer timer(log, "check");
    auto problems = checkAgainstModel(result.mesh, model);
    if (!problems.empty()) {
      std::string msg = model.sourceName() + ": the mesh failed its checks:";
      for (size_t i = 0; i < problems.size() && i < 10; ++i) msg += "\n  " + problems[i];
      throwMeshing(msg);
    }
    result.times.check = timer.done("valid");
  }
  return result;
}

}  // namespace galm::driver
