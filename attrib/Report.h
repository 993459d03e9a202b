#pragma once
/// \file Report.h
/// What an attribute file will do on a model (`galm attrib MODEL ATTRIB`): per face use the
/// rule that selected it and its layers evaluated at the face centroid with their range over
/// the face's model vertices; sizes per face, edge and region; thickness requests; warnings.

#include <string>

#include "attrib/AttributeSet.h"
#include "model/Model.h"

namespace galm::attrib {

/// The report as aligned text tables.
std::string reportText(const AttributeSet& set, const model::Model& model);

/// The same as one JSON object (keys documented in docs/attributes.md).
std::string reportJson(const AttributeSet& set, const model::Model& model);

}  // namespace galm::attrib
