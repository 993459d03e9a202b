#pragma once
// A hybrid layer mesh built in code, for the tests of the solver writers.
#include <memory>

#include "attrib/AttributeSet.h"
#include "driver/Pipeline.h"
#include "model/Construct.h"

namespace galm::testing {

// A cube (half width 1) in a box (half width 3) meshed at size 0.3, five layers on the cube
// merged into hybrid cells: prisms, pyramids at blends and transitions, tets.
inline driver::PipelineResult hybridCubeInBox() {
  const model::Model m = model::makeCubeInBox(1.0, 3.0);
  driver::PipelineOptions opt;
  opt.surface.size = 0.3;
  opt.hybrid = true;
  opt.attributes = std::make_shared<const attrib::AttributeSet>(attrib::parseAttributes(
      "faces:\n  - select: {inside: [-1.01, -1.01, -1.01, 1.01, 1.01, 1.01]}\n"
      "    layers: {first: 0.01, ratio: 1.3, count: 5}\n",
      "case.yaml", m));
  return driver::runPipeline(m, opt);
}

}  // namespace galm::testing
