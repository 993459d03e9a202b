// The canonical copy (Canonical.h). Its reals are rounded through OCCT's own BREP text: the
// copy is written, every number in it rounded, and read back. That reaches every kind of
// curve and surface (B-splines, offsets, revolutions, pcurves, ...) with OCCT's serialiser,
// where a BRepTools_Modification would need a rounded copy of each Geom class by hand.

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <TopTools_FormatVersion.hxx>

#include "common/Normalise.h"
#include "model/Canonical.h"
#include "model/ModelImpl.h"
#include "model/Scaled.h"

namespace galm::model {

namespace {

// A token of the text that is a number (integers too: canonicalReal keeps an integer below
// 2^kCanonicalBits as it is, and the token then keeps its spelling, "+3" included).
bool isNumber(const std::string& token, double& value) {
  if (token.empty()) return false;
  for (char c : token)
    if (!std::isdigit(static_cast<unsigned char>(c)) && c != '+' && c != '-' && c != '.' && c != 'e' && c != 'E')
      return false;
  char* end = nullptr;
  value = std::strtod(token.c_str(), &end);
  return end == token.c_str() + token.size();
}

// The BREP text with every number rounded, but for the Locations section: placements are
// rigid, and rounded entries would no longer make a rotation (the scaled copy's geometry
// carries the scale itself; BRepBuilderAPI_Transform rebuilds it).
std::string roundedText(const std::string& text) {
  std::istringstream in(text);
  std::string out, line;
  out.reserve(text.size());
  bool inLocations = false;
  while (std::getline(in, line)) {
    if (line.rfind("Locations", 0) == 0) inLocations = true;
    else if (line.rfind("Curve2ds", 0) == 0) inLocations = false;
    if (inLocations) {
      out += line;
      out += '\n';
      continue;
    }
    size_t i = 0;
    while (i < line.size()) {
      if (std::isspace(static_cast<unsigned char>(line[i]))) {
        out += line[i++];
        continue;
      }
      size_t j = i;
      while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
      const std::string token = line.substr(i, j - i);
      double v = 0;
      const bool number = isNumber(token, v);
      const double r = number ? canonicalReal(v) : v;
      // A zero keeps no sign: -0 and 0 are the same rounded value (Normalise.h).
      if (number && (r != v || std::signbit(v))) {
        char buf[40];
        std::snprintf(buf, sizeof buf, "%.17g", r);
        out += buf;
      } else {
        out += token;
      }
      i = j;
    }
    out += '\n';
  }
  return out;
}

// The rounded copy of `scaled`, numbered alike; throws Standard_Failure or Error if OCCT
// cannot read the rounded text back or the numbering differs.
Model roundedModel(const Model& scaled) {
  const ModelImpl& m = ModelImpl::of(scaled);
  std::ostringstream written;
  written.precision(17);
  BRepTools::Write(m.shape, written, /*withTriangles=*/false, /*withNormals=*/false,
                   TopTools_FormatVersion_CURRENT);
  std::istringstream rounded(roundedText(written.str()));
  ConformResult copy;
  BRep_Builder builder;
  BRepTools::Read(copy.shape, rounded, builder);
  if (copy.shape.IsNull()) throwMeshing("OCCT read back no shape");
  copy.warnings = m.warnings;
  // The text keeps the shape's structure, so the copy is numbered alike (checked below).
  Model out = ModelImpl::build(std::move(copy), m.source);
  for (int d = 0; d < 4; ++d) {
    if (out.count(d) != scaled.count(d)) throwMeshing("the rounded copy has other entities");
    for (int tag = 0; tag < scaled.count(d); ++tag) out.setName(EntityId{d, tag}, scaled.name(EntityId{d, tag}));
  }
  // Each vertex where it was, up to the rounding: the numbering is the same.
  const double near = std::ldexp(scaled.boundingBox().diagonal(), -(kCanonicalBits - 4));
  for (int v = 0; v < scaled.count(0); ++v)
    if ((out.vertexPoint(v) - scaled.vertexPoint(v)).norm() > near)
      throwMeshing("the rounded copy numbers its vertices otherwise");
  return out;
}

}  // namespace

CanonicalCopy canonicalModel(const Model& model, double factor) {
  Model scaled = scaledModel(model, factor);
  try {
    return {roundedModel(scaled), {}};
  } catch (const Standard_Failure& failure) {
    return {std::move(scaled), std::string("OCCT: ") + failure.GetMessageString()};
  } catch (const Error& e) {
    return {std::move(scaled), e.what()};
  }
}

}  // namespace galm::model
