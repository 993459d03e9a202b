#pragma once
/// \file AttributeFile.h
/// An attribute file as written (docs/attributes.md): YAML read into rules that keep the
/// place of every value, with unknown keys and wrong types reported, before any model is
/// looked at. AttributeSet resolves these rules against a model.

#include <optional>
#include <string>
#include <vector>

#include "attrib/Diagnostics.h"
#include "attrib/Expression.h"
#include "attrib/Selection.h"
#include "attrib/SpacingLaws.h"

namespace galm::attrib {

/// First layer thickness from a target y+ (attrib::firstLayerFromYPlus).
struct YPlusSpec {
  Expression yPlus;      ///< target y+ of the first node
  Expression reynolds;   ///< Reynolds number based on `length`
  Expression length;     ///< reference length (model units)
  SourceMark mark;       ///< where the `{yplus: ...}` map was written
};

/// Which uses of a selected face get layers.
enum class IntoKind {
  Default,  ///< every use of the face that bounds a region
  Both,     ///< the same, written out (`into: both`)
  Region,   ///< only the uses that bound region `intoRegion`
};

/// The `layers:` of a face rule, as written.
struct LayerRuleSpec {
  bool none = false;                  ///< `layers: none`: no layers on the selected uses
  std::optional<Expression> first;    ///< first layer thickness t0
  std::optional<YPlusSpec> yPlus;     ///< t0 from y+ instead of `first`
  std::optional<Expression> total;    ///< total thickness T
  std::optional<Expression> ratio;    ///< growth ratio r
  std::optional<Expression> count;    ///< number of layers (rounded to the nearest integer)
  std::optional<Expression> alpha;    ///< adaptive law: last layer = alpha * local size (0.5)
  GrowthLaw law = GrowthLaw::Geometric;  ///< growth law (default geometric)
  IntoKind into = IntoKind::Default;  ///< which uses of the face
  int intoRegion = -1;                ///< the region for IntoKind::Region
  SourceMark mark;                    ///< where the `layers:` value was written
  SourceMark intoMark;                ///< where `into:` was written
};

/// The boundary type a face rule's `bc:` gives its faces (what solvers call the boundary
/// condition's kind; the values themselves are set in the solver).
enum class BoundaryType { Wall, Symmetry, Inflow, Outflow, Farfield };

/// The `bc:` word of a boundary type.
const char* nameOf(BoundaryType type);

/// One entry of `faces:`.
struct FaceRule {
  int index = 0;                       ///< position in `faces:` (0-based)
  SourceMark mark;                     ///< where the rule starts
  Selection select;                    ///< the faces
  std::optional<LayerRuleSpec> layers; ///< layers, if the rule sets them
  std::optional<Expression> size;      ///< mesh size on the faces, if the rule sets it
  std::optional<BoundaryType> bc;      ///< boundary type of the faces, if the rule sets it
};

/// One entry of `edges:` or `regions:` (a size on the selected entities).
struct SizeRule {
  int index = 0;     ///< position in its list
  SourceMark mark;   ///< where the rule starts
  Selection select;  ///< the edges or regions
  Expression size;   ///< the mesh size there
};

/// One entry of `thickness:`: elements wanted through thin sections of regions or faces.
struct ThicknessRule {
  int index = 0;                    ///< position in `thickness:`
  SourceMark mark;                  ///< where the rule starts
  int dim = 3;                      ///< 3: `select:` names regions; 2: `faces:` names faces
  Selection select;                 ///< the regions or faces
  int elements = 0;                 ///< elements through the thickness (>= 1)
};

/// The rules of one attribute file.
struct AttributeFile {
  std::string fileName;                  ///< as given (used in every message)
  std::optional<Expression> size;        ///< global mesh size
  std::vector<FaceRule> faces;           ///< `faces:` rules in file order
  std::vector<SizeRule> edges;           ///< `edges:` rules in file order
  std::vector<SizeRule> regions;         ///< `regions:` rules in file order
  std::vector<ThicknessRule> thickness;  ///< `thickness:` rules in file order

  /// Parses YAML text. Every problem goes to `diag` (located); rules with errors are left
  /// out of the result. Never throws for bad input.
  static AttributeFile parse(const std::string& text, const std::string& fileName,
                             Diagnostics& diag);
  /// Reads and parses a file. Throws Error(Input) naming the file if it is missing,
  /// unreadable or empty; other problems go to `diag`.
  static AttributeFile read(const std::string& path, Diagnostics& diag);
};

}  // namespace galm::attrib
