#include "attrib/AttributeSet.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

#include "common/Error.h"

namespace galm::attrib {

namespace {

int sideIndex(int side) { return side < 0 ? 0 : 1; }

std::string at(const Vec3& p) {
  return "(" + formatNumber(p.x()) + ", " + formatNumber(p.y()) + ", " + formatNumber(p.z()) + ")";
}

// Validates values at sample points. The first problem of each written value is reported
// once: the same constant wrong at every face of `select: all` is one mistake, not 17.
class Validator {
 public:
  explicit Validator(Diagnostics& diag) : diag_(diag) {}

  // Evaluates e at p; reports and returns nullopt if non-finite or not above `lower`
  // (strictly if `strict`).
  std::optional<double> value(const Expression& e, const Vec3& p, const std::string& where,
                              const std::string& what, double lower, bool strict) {
    double v = e.evaluate(p);
    if (!std::isfinite(v)) {
      report(e.mark(), where + ": " + what + " '" + e.text() + "' is " +
                           (std::isnan(v) ? "not a number" : "infinite") + " at " + at(p));
      return std::nullopt;
    }
    if (strict ? !(v > lower) : !(v >= lower)) {
      std::string bound = strict ? "positive" : ">= " + formatNumber(lower);
      report(e.mark(), where + ": " + what + " must be " + bound + ", got " + formatNumber(v) +
                           (e.isConstant() ? "" : " ('" + e.text() + "' at " + at(p) + ")"));
      return std::nullopt;
    }
    return v;
  }

  void report(const SourceMark& mark, const std::string& message) {
    if (reported_.insert({mark.line, mark.column}).second) diag_.error(mark, message);
  }

 private:
  Diagnostics& diag_;
  std::set<std::pair<int, int>> reported_;
};

}  // namespace

std::vector<Vec3> AttributeSet::samplePoints(const model::Model& model, EntityId e) {
  std::vector<Vec3> points{model.centroid(e)};
  std::set<int> vertices;
  if (e.dim == 0) return points;
  std::vector<int> edges;
  if (e.dim == 1) edges = {e.tag};
  if (e.dim == 2) edges = model.boundary(e);
  if (e.dim == 3)
    for (int f : model.boundary(e))
      for (int ed : model.boundary(EntityId{2, f})) edges.push_back(ed);
  for (int ed : edges)
    for (int v : model.boundary(EntityId{1, ed})) vertices.insert(v);
  for (int v : vertices) points.push_back(model.vertexPoint(v));
  return points;
}

LayerParams AttributeSet::paramsAt(const UseLayers& l, const Vec3& p) const {
  LayerParams params;
  params.law = l.spec.law;
  if (l.spec.first) params.first = l.spec.first->evaluate(p);
  if (l.spec.yPlus)
    params.first = firstLayerFromYPlus(l.spec.yPlus->yPlus.evaluate(p),
                                       l.spec.yPlus->reynolds.evaluate(p),
                                       l.spec.yPlus->length.evaluate(p));
  if (l.spec.total) params.total = l.spec.total->evaluate(p);
  if (l.spec.ratio) params.ratio = l.spec.ratio->evaluate(p);
  if (l.spec.count) params.count = std::round(l.spec.count->evaluate(p));
  return params;
}

LayerStack AttributeSet::stackAt(const UseLayers& l, const Vec3& p) const {
  const double alpha = l.spec.alpha ? l.spec.alpha->evaluate(p) : 0.5;
  return resolveLayers(paramsAt(l, p), localSizeAt(l.use.face, p), alpha);
}

std::optional<BoundaryType> AttributeSet::boundaryTypeOf(int face) const {
  if (face < 0 || size_t(face) >= bcRule_.size() || bcRule_[size_t(face)] < 0) return std::nullopt;
  return file_.faces[size_t(bcRule_[size_t(face)])].bc;
}

const UseLayers* AttributeSet::layersOf(FaceUse use) const {
  auto it = std::lower_bound(layers_.begin(), layers_.end(), use,
                             [](const UseLayers& a, const FaceUse& b) { return a.use < b; });
  return it != layers_.end() && it->use == use ? &*it : nullptr;
}

int AttributeSet::layerRuleOf(FaceUse use) const {
  if (use.face < 0 || size_t(use.face) >= layerRule_.size()) return -1;
  return layerRule_[use.face][sideIndex(use.side)];
}

std::optional<double> AttributeSet::globalSize() const {
  if (!file_.size) return std::nullopt;
  return file_.size->evaluate(Vec3::Zero());
}

double AttributeSet::faceSizeAt(int face, const Vec3& p) const {
  if (faceSizes_[face]) return faceSizes_[face]->size.evaluate(p);
  double h = 0;
  for (int r : faceRegions_[face])
    if (r >= 0 && regionSizes_[r]) {
      double hr = regionSizes_[r]->size.evaluate(p);
      h = h > 0 ? std::min(h, hr) : hr;
    }
  return h;
}

bool AttributeSet::faceSizeIsConstant(int face) const {
  if (faceSizes_[face]) return faceSizes_[face]->size.isConstant();
  for (int r : faceRegions_[face])
    if (r >= 0 && regionSizes_[r] && !regionSizes_[r]->size.isConstant()) return false;
  return true;
}

double AttributeSet::edgeSizeAt(int edge, const Vec3& p) const {
  return edgeSizes_[edge] ? edgeSizes_[edge]->size.evaluate(p) : 0.0;
}

double AttributeSet::localSizeAt(int face, const Vec3& p) const {
  double h = faceSizeAt(face, p);
  if (h > 0) return h;
  if (auto g = globalSize()) return *g;
  return fallbackSize_;
}

namespace {

// Checks the layer values of one rule at one point of one face use, then resolves them;
// returns false after reporting the first problem.
bool validateLayersAt(const AttributeSet& set, const UseLayers& l, const Vec3& p, Validator& check) {
  const LayerRuleSpec& s = l.spec;
  // A rule that selects nothing is still checked, at the model's centre (region -1).
  const std::string where =
      l.region < 0 ? "at the model's centre" : "face " + std::to_string(l.use.face);
  std::optional<double> first, total;
  if (s.first && !(first = check.value(*s.first, p, where, "first layer", 0, true))) return false;
  if (s.yPlus) {
    if (!check.value(s.yPlus->yPlus, p, where, "yplus", 0, true) ||
        !check.value(s.yPlus->reynolds, p, where, "reynolds", 0, true) ||
        !check.value(s.yPlus->length, p, where, "length", 0, true))
      return false;
  }
  if (s.total && !(total = check.value(*s.total, p, where, "total thickness", 0, true))) return false;
  if (s.ratio && !check.value(*s.ratio, p, where, "ratio", 1, false)) return false;
  if (s.count) {
    double c = s.count->evaluate(p);
    if (std::isfinite(c) && std::round(c) < 1) {
      check.report(s.count->mark(), where + ": count must be at least 1, got " + formatNumber(c) +
                                        (s.count->isConstant() ? "" : " at " + at(p)));
      return false;
    }
    if (!check.value(*s.count, p, where, "count", 0, true)) return false;
  }
  if (s.alpha && !check.value(*s.alpha, p, where, "alpha", 0, true)) return false;
  if (first && total && *first > *total) {
    check.report(s.first->mark(), where + ": first layer " + formatNumber(*first) +
                                      " is thicker than the total " + formatNumber(*total));
    return false;
  }
  try {
    LayerStack stack = set.stackAt(l, p);
    (void)stack;
  } catch (const std::exception& e) {
    // resolveLayers says why the combination does not work (an input error of the spacing laws).
    check.report(s.mark, where + ": " + e.what());
    return false;
  }
  return true;
}

}  // namespace

// The steps of AttributeSet::resolve, in order (a friend of AttributeSet: they fill its
// tables). Each rule list resolves as "the last rule wins" per entity; every rule that
// selects nothing, or is overridden everywhere, gets a warning.
struct AttributeResolver {
  AttributeSet& set;
  const AttributeFile& file;
  const model::Model& model;
  Diagnostics& diag;
  Validator check;
  Diagnostics warnings;
  Vec3 origin;  // where constants of rules that select nothing are checked

  AttributeResolver(AttributeSet& s, const AttributeFile& f, const model::Model& m, Diagnostics& d)
      : set(s), file(f), model(m), diag(d), check(d),
        origin(m.boundingBox().diagonal() > 0 ? Vec3(0.5 * (m.boundingBox().lo + m.boundingBox().hi))
                                              : Vec3::Zero()) {}

  // Every table sized to the model, the face uses' regions filled in.
  void sizeTables() {
    set.file_ = file;
    set.fallbackSize_ = model.boundingBox().diagonal() / 40.0;
    const int nf = model.count(2), ne = model.count(1), nr = model.count(3);
    set.faceRegions_.assign(nf, {-1, -1});
    for (int f = 0; f < nf; ++f)
      for (int s : {-1, 1})
        if (auto r = model.regionOf(FaceUse{f, s})) set.faceRegions_[f][sideIndex(s)] = *r;
    set.layerRule_.assign(nf, {-1, -1});
    set.faceSizes_.assign(nf, std::nullopt);
    set.bcRule_.assign(nf, -1);
    set.edgeSizes_.assign(ne, std::nullopt);
    set.regionSizes_.assign(nr, std::nullopt);
  }

  // Faces: the last rule wins per face use (layers) and per face (size, bc). Returns the
  // faces each rule selects.
  std::vector<std::vector<int>> resolveFaceRules() {
    std::vector<std::vector<int>> selected(file.faces.size());
    for (size_t i = 0; i < file.faces.size(); ++i) {
      const FaceRule& rule = file.faces[i];
      selected[i] = selectEntities(rule.select, model, 2, diag);
      for (int f : selected[i]) {
        if (rule.layers) assignLayerRule(int(i), *rule.layers, f);
        if (rule.size) set.faceSizes_[f] = SizeSource{int(i), *rule.size};
        if (rule.bc) set.bcRule_[f] = int(i);
      }
    }
    for (int f = 0; f < model.count(2); ++f)
      for (int s : {-1, 1}) {
        int i = set.layerRule_[f][sideIndex(s)];
        if (i >= 0 && !file.faces[i].layers->none)
          set.layers_.push_back(UseLayers{FaceUse{f, s}, set.faceRegions_[f][sideIndex(s)], i,
                                          *file.faces[i].layers});
      }
    for (size_t i = 0; i < file.faces.size(); ++i) {
      const FaceRule& rule = file.faces[i];
      bool owns = false;
      for (int f : selected[i]) {
        owns = owns || (rule.size && set.faceSizes_[f]->rule == int(i)) || set.bcRule_[f] == int(i) ||
               set.layerRule_[f][0] == int(i) || set.layerRule_[f][1] == int(i);
      }
      if (selected[i].empty())
        warnings.warn(rule.select.mark, "faces[" + std::to_string(i) + "] selects no face");
      else if (!owns)
        warnings.warn(rule.mark, "faces[" + std::to_string(i) + "] is overridden everywhere by later rules");
    }
    return selected;
  }

  // Layer rule i on the uses of face f it reaches (both, or the one into its region).
  void assignLayerRule(int i, const LayerRuleSpec& l, int f) {
    std::vector<int> sides;
    for (int s : {-1, 1}) {
      int r = set.faceRegions_[f][sideIndex(s)];
      if (r < 0) continue;
      if (l.into == IntoKind::Region && r != l.intoRegion) continue;
      sides.push_back(s);
    }
    if (l.into == IntoKind::Region && sides.empty()) {
      std::string bounds;
      for (int r : set.faceRegions_[f])
        if (r >= 0 && bounds.find("region " + std::to_string(r)) == std::string::npos)
          bounds += (bounds.empty() ? "region " : " and region ") + std::to_string(r);
      diag.error(l.intoMark, "face " + std::to_string(f) + " does not bound region " + std::to_string(l.intoRegion) +
                                 " (it bounds " + (bounds.empty() ? "no region" : bounds) + ")");
    }
    for (int s : sides) set.layerRule_[f][sideIndex(s)] = i;
  }

  // Edges and regions: sizes, the last rule wins; every value checked where it applies.
  void resolveSizeRules(const std::vector<SizeRule>& rules, int dim, std::vector<std::optional<SizeSource>>& out,
                        const char* list) {
    std::vector<std::vector<int>> sel(rules.size());
    for (size_t i = 0; i < rules.size(); ++i) {
      sel[i] = selectEntities(rules[i].select, model, dim, diag);
      for (int e : sel[i]) out[e] = SizeSource{int(i), rules[i].size};
    }
    for (size_t i = 0; i < rules.size(); ++i) {
      bool owns = false;
      for (int e : sel[i]) owns = owns || out[e]->rule == int(i);
      const std::string name = std::string(list) + "[" + std::to_string(i) + "]";
      if (sel[i].empty())
        warnings.warn(rules[i].select.mark, name + " selects no " + entityWord(dim));
      else if (!owns)
        warnings.warn(rules[i].mark, name + " is overridden everywhere by later rules");
      if (sel[i].empty()) check.value(rules[i].size, origin, name, "size", 0, true);
      for (int e : sel[i])
        for (const Vec3& p : AttributeSet::samplePoints(model, EntityId{dim, e}))
          if (!check.value(rules[i].size, p, std::string(entityWord(dim)) + " " + std::to_string(e), "size", 0,
                           true))
            break;
    }
  }

  // Thickness requests: the last rule wins per region / face; regions first, then faces.
  void resolveThickness() {
    std::map<EntityId, ThicknessRequest> requests;
    std::vector<std::vector<int>> tsel(file.thickness.size());
    for (size_t i = 0; i < file.thickness.size(); ++i) {
      const ThicknessRule& rule = file.thickness[i];
      tsel[i] = selectEntities(rule.select, model, rule.dim, diag);
      for (int e : tsel[i])
        requests[EntityId{rule.dim, e}] = ThicknessRequest{EntityId{rule.dim, e}, rule.elements, int(i)};
    }
    for (size_t i = 0; i < file.thickness.size(); ++i) {
      const ThicknessRule& rule = file.thickness[i];
      bool owns = false;
      for (int e : tsel[i]) owns = owns || requests[EntityId{rule.dim, e}].rule == int(i);
      const std::string name = "thickness[" + std::to_string(i) + "]";
      if (tsel[i].empty()) warnings.warn(rule.select.mark, name + " selects no " + entityWord(rule.dim));
      else if (!owns) warnings.warn(rule.mark, name + " is overridden everywhere by later rules");
    }
    for (auto& [e, r] : requests) set.thickness_.push_back(r);
    std::sort(set.thickness_.begin(), set.thickness_.end(), [](const auto& a, const auto& b) {
      return a.entity.dim != b.entity.dim ? a.entity.dim > b.entity.dim : a.entity.tag < b.entity.tag;
    });
  }

  // Face sizes and layers: every value at every sample point of every face the rule
  // selects (also where a later rule overrides it: a wrong value is a mistake wherever it is).
  void validateFaceValues(const std::vector<std::vector<int>>& selected) {
    const int nf = model.count(2);
    std::vector<std::vector<Vec3>> points(nf);
    auto pointsOf = [&](int f) -> const std::vector<Vec3>& {
      if (points[f].empty()) points[f] = AttributeSet::samplePoints(model, EntityId{2, f});
      return points[f];
    };
    for (size_t i = 0; i < file.faces.size(); ++i) {
      const FaceRule& rule = file.faces[i];
      const std::string name = "faces[" + std::to_string(i) + "]";
      if (rule.size) {
        if (selected[i].empty()) check.value(*rule.size, origin, name, "size", 0, true);
        for (int f : selected[i])
          for (const Vec3& p : pointsOf(f))
            if (!check.value(*rule.size, p, "face " + std::to_string(f), "size", 0, true)) break;
      }
      if (!rule.layers || rule.layers->none) continue;
      bool any = false;
      for (int f : selected[i])
        for (int s : {-1, 1}) {
          int r = set.faceRegions_[f][sideIndex(s)];
          if (r < 0 || (rule.layers->into == IntoKind::Region && r != rule.layers->intoRegion)) continue;
          any = true;
          UseLayers l{FaceUse{f, s}, r, int(i), *rule.layers};
          for (const Vec3& p : pointsOf(f))
            if (!validateLayersAt(set, l, p, check)) break;
        }
      if (!any) {
        // Still check constants of a rule that selects nothing, where the model's middle is.
        UseLayers l{FaceUse{0, 1}, -1, int(i), *rule.layers};
        if (nf > 0) validateLayersAt(set, l, origin, check);
      }
    }
  }
};

AttributeSet AttributeSet::resolve(const AttributeFile& file, const model::Model& model,
                                   Diagnostics& diag) {
  AttributeSet set;
  AttributeResolver r(set, file, model, diag);
  r.sizeTables();
  if (file.size) r.check.value(*file.size, r.origin, "global", "size", 0, true);
  const std::vector<std::vector<int>> selected = r.resolveFaceRules();
  r.resolveSizeRules(file.edges, 1, set.edgeSizes_, "edges");
  r.resolveSizeRules(file.regions, 3, set.regionSizes_, "regions");
  r.resolveThickness();
  r.validateFaceValues(selected);
  set.warnings_ = r.warnings.warnings();
  return set;
}

AttributeSet parseAttributes(const std::string& text, const std::string& fileName,
                             const model::Model& model) {
  Diagnostics diag;
  AttributeFile file = AttributeFile::parse(text, fileName, diag);
  AttributeSet set = AttributeSet::resolve(file, model, diag);
  diag.throwIfErrors();
  return set;
}

AttributeSet loadAttributes(const std::string& path, const model::Model& model) {
  Diagnostics diag;
  AttributeFile file = AttributeFile::read(path, diag);
  AttributeSet set = AttributeSet::resolve(file, model, diag);
  diag.throwIfErrors();
  return set;
}

}  // namespace galm::attrib
