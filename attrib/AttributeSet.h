#pragma once
/// \file AttributeSet.h
/// An attribute file resolved against a model: per face use its layer specification and
/// the rule that selected it, per face, edge and region its mesh size, and the thickness
/// requests; validated by evaluating every value at the centroid and the model vertices of
/// each selected entity before any meshing.

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "attrib/AttributeFile.h"
#include "attrib/SpacingLaws.h"
#include "model/Model.h"

namespace galm::attrib {

/// The layers of one face use and where they came from.
struct UseLayers {
  FaceUse use;          ///< the face use the layers grow from
  int region = -1;      ///< the region they grow into
  int rule = -1;        ///< index of the `faces:` rule that selected this use last
  LayerRuleSpec spec;   ///< that rule's layers
};

/// The mesh size of one entity and the rule it came from.
struct SizeSource {
  int rule = -1;     ///< index of the rule in its list (`faces:`, `edges:` or `regions:`)
  Expression size;   ///< the size (a constant or an expression in x, y, z)
};

/// Elements wanted through the thin sections of one region or face.
struct ThicknessRequest {
  EntityId entity;    ///< a region (dim 3) or a face (dim 2)
  int elements = 0;   ///< elements through the thickness
  int rule = -1;      ///< index of the `thickness:` rule
};

/// An attribute file resolved against a model. Keeps a copy of the file's rules.
class AttributeSet {
 public:
  /// Resolves `file` against `model`: selections, overrides (a later rule wins for the
  /// entities it selects), `into` regions, and validation of every value at the centroid
  /// and the model vertices of each selected entity. Problems go to `diag`.
  static AttributeSet resolve(const AttributeFile& file, const model::Model& model,
                              Diagnostics& diag);

  /// The rules as read.
  const AttributeFile& file() const { return file_; }
  /// Face uses that get layers, sorted by face then side (-1 before +1).
  const std::vector<UseLayers>& layers() const { return layers_; }
  /// The layers of `use`, or nullptr if it has none.
  const UseLayers* layersOf(FaceUse use) const;
  /// The rule (index into faces) that decided the layers of `use` (including `layers:
  /// none`), -1 if no rule selected it.
  int layerRuleOf(FaceUse use) const;

  /// The boundary type `bc:` gives `face` (the last rule that sets it), if any.
  std::optional<BoundaryType> boundaryTypeOf(int face) const;

  /// The file's global size, if it gives one.
  std::optional<double> globalSize() const;
  /// The face rule size of each face (nullopt: no face rule sets it).
  const std::vector<std::optional<SizeSource>>& faceSizes() const { return faceSizes_; }
  /// The edge rule size of each edge.
  const std::vector<std::optional<SizeSource>>& edgeSizes() const { return edgeSizes_; }
  /// The region rule size of each region.
  const std::vector<std::optional<SizeSource>>& regionSizes() const { return regionSizes_; }
  /// Size asked for on `face` at p: its face rule, else the smallest size of the regions it
  /// bounds, else 0 (nothing asked; the global size applies).
  double faceSizeAt(int face, const Vec3& p) const;
  /// True if faceSizeAt(face, .) does not depend on the point.
  bool faceSizeIsConstant(int face) const;
  /// Size asked for on `edge` at p by an edge rule, else 0.
  double edgeSizeAt(int edge, const Vec3& p) const;
  /// The local mesh size the adaptive law uses on `face` at p: faceSizeAt, else the global
  /// size of the file, else the model's bounding-box diagonal / 40 (galm mesh's default).
  double localSizeAt(int face, const Vec3& p) const;

  /// Thickness requests after overrides, regions first then faces, by tag.
  const std::vector<ThicknessRequest>& thickness() const { return thickness_; }

  /// The user's parameters of `layers` evaluated at p (y+ turned into a first thickness).
  LayerParams paramsAt(const UseLayers& layers, const Vec3& p) const;
  /// The resolved layer stack of `layers` at p (resolveLayers with the local size).
  LayerStack stackAt(const UseLayers& layers, const Vec3& p) const;

  /// Warnings found while resolving (unused and overridden rules), full lines.
  const std::vector<std::string>& warnings() const { return warnings_; }

  /// Points where values are validated on a model entity: its centroid, then its model
  /// vertices (face -> edges -> vertices).
  static std::vector<Vec3> samplePoints(const model::Model& model, EntityId e);

 private:
  friend struct AttributeResolver;  // resolve's steps (AttributeSet.cpp)
  AttributeFile file_;
  std::vector<UseLayers> layers_;
  std::vector<std::array<int, 2>> layerRule_;  // [face][side -1, +1] -> rule, -1 none
  std::vector<std::optional<SizeSource>> faceSizes_, edgeSizes_, regionSizes_;
  std::vector<std::array<int, 2>> faceRegions_;  // [face][side -1, +1] -> region, -1 none
  std::vector<int> bcRule_;                       // [face] -> the rule that set its bc, -1 none
  std::vector<ThicknessRequest> thickness_;
  std::vector<std::string> warnings_;
  double fallbackSize_ = 0;
};

/// Reads, parses and resolves an attribute file against `model`. Throws one
/// Error(Input) whose message holds every error line ("file:line:column: message").
AttributeSet loadAttributes(const std::string& path, const model::Model& model);

/// Parses and resolves attribute text (for tests); `fileName` is used in messages.
AttributeSet parseAttributes(const std::string& text, const std::string& fileName,
                             const model::Model& model);

}  // namespace galm::attrib
