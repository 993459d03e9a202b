#include "attrib/AttributeFile.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "common/Error.h"

namespace galm::attrib {

namespace {

// Reads one file's YAML into rules. Every method reports into diag_ and returns nothing
// (or an empty optional) for a part that has errors, so that one pass finds them all.
class Reader {
 public:
  Reader(std::string file, Diagnostics& diag) : file_(std::move(file)), diag_(diag) {}

  SourceMark markOf(const YAML::Node& n) const {
    YAML::Mark m = n.Mark();
    if (m.line < 0) return SourceMark{file_, 0, 0};
    return SourceMark{file_, m.line + 1, m.column + 1};
  }

  void error(const YAML::Node& at, const std::string& msg) { diag_.error(markOf(at), msg); }

  static std::string kindOf(const YAML::Node& n) {
    switch (n.Type()) {
      case YAML::NodeType::Map: return "a map";
      case YAML::NodeType::Sequence: return "a list";
      case YAML::NodeType::Scalar: return "'" + n.Scalar() + "'";
      default: return "nothing";
    }
  }

  // The keys of a map, checked against the allowed ones; duplicates are errors too (YAML
  // says keys are unique, and yaml-cpp would silently keep one of them).
  bool checkKeys(const YAML::Node& map, std::initializer_list<const char*> allowed,
                 const std::string& what) {
    bool ok = true;
    std::set<std::string> seen;
    for (auto it = map.begin(); it != map.end(); ++it) {
      const YAML::Node& key = it->first;
      if (!key.IsScalar()) {
        error(key, "a key of " + what + " must be a name, got " + kindOf(key));
        ok = false;
        continue;
      }
      std::string k = key.Scalar();
      bool known = false;
      std::string list;
      for (const char* a : allowed) {
        known = known || k == a;
        list += std::string(list.empty() ? "" : ", ") + a;
      }
      if (!known) {
        error(key, "unknown key '" + k + "' in " + what + " (expected " + list + ")");
        ok = false;
      } else if (!seen.insert(k).second) {
        error(key, "duplicate key '" + k + "' in " + what);
        ok = false;
      }
    }
    return ok;
  }

  std::optional<Expression> number(const YAML::Node& n, const std::string& what) {
    if (!n.IsScalar()) {
      error(n, what + " must be a number or an expression in x, y, z, got " + kindOf(n));
      return std::nullopt;
    }
    try {
      return Expression::parse(n.Scalar(), markOf(n));
    } catch (const Error& e) {
      diag_.errorLine(e.what());
      return std::nullopt;
    }
  }

  // A constant number (box corners, thickness elements): a formula without x, y, z is fine.
  std::optional<double> constant(const YAML::Node& n, const std::string& what) {
    auto e = number(n, what);
    if (!e) return std::nullopt;
    if (!e->isConstant()) {
      error(n, what + " must be a number, not an expression in x, y, z: '" + e->text() + "'");
      return std::nullopt;
    }
    double v = e->evaluate(Vec3::Zero());
    if (!std::isfinite(v)) {
      error(n, what + " must be finite, got '" + e->text() + "'");
      return std::nullopt;
    }
    return v;
  }

  std::optional<SelectItem> selectItem(const YAML::Node& n, int dim) {
    SelectItem item;
    item.mark = markOf(n);
    const std::string word = entityWord(dim);
    if (n.IsScalar()) {
      const std::string& s = n.Scalar();
      // A plain (unquoted) integer is an id; a quoted one is a name ("12" may be a CAD name).
      bool plain = n.Tag() != "!";
      if (plain && s == "all") return item;
      if (plain && !s.empty() && s.find_first_not_of("+-0123456789") == std::string::npos) {
        char* end = nullptr;
        long v = std::strtol(s.c_str(), &end, 10);
        if (*end != '\0' || v < 0 || v > 1000000000) {
          error(n, word + " id must be a non-negative integer, got '" + s + "'");
          return std::nullopt;
        }
        item.kind = SelectItem::Kind::Id;
        item.id = int(v);
        return item;
      }
      if (s.empty()) {
        error(n, "empty name in a selection");
        return std::nullopt;
      }
      item.kind = SelectItem::Kind::Name;
      item.pattern = s;
      return item;
    }
    if (n.IsMap()) {
      if (!checkKeys(n, {"inside", "name", "id"}, "a selection")) return std::nullopt;
      if (n.size() != 1) {
        error(n, "a selection map has exactly one of inside, name, id");
        return std::nullopt;
      }
      const std::string key = n.begin()->first.Scalar();
      const YAML::Node v = n.begin()->second;
      if (key == "name") {
        if (!v.IsScalar() || v.Scalar().empty()) {
          error(v, "name must be a glob pattern, got " + kindOf(v));
          return std::nullopt;
        }
        item.kind = SelectItem::Kind::Name;
        item.pattern = v.Scalar();
        return item;
      }
      if (key == "id") {
        auto id = constant(v, word + " id");
        if (!id) return std::nullopt;
        if (*id < 0 || *id != std::floor(*id) || *id > 1e9) {
          error(v, word + " id must be a non-negative integer, got '" + v.Scalar() + "'");
          return std::nullopt;
        }
        item.kind = SelectItem::Kind::Id;
        item.id = int(*id);
        return item;
      }
      // inside: [xmin, ymin, zmin, xmax, ymax, zmax]
      if (!v.IsSequence() || v.size() != 6) {
        error(v, "inside must be a list of 6 numbers [xmin, ymin, zmin, xmax, ymax, zmax], got " +
                     kindOf(v) + (v.IsSequence() ? " of " + std::to_string(v.size()) : ""));
        return std::nullopt;
      }
      double c[6];
      for (int i = 0; i < 6; ++i) {
        auto x = constant(v[i], "a box corner");
        if (!x) return std::nullopt;
        c[i] = *x;
      }
      for (int i = 0; i < 3; ++i)
        if (c[i] > c[i + 3]) {
          error(v, "inside: the minimum " + std::string(1, char('x' + i)) + " " + formatNumber(c[i]) +
                       " is larger than the maximum " + formatNumber(c[i + 3]));
          return std::nullopt;
        }
      item.kind = SelectItem::Kind::Inside;
      item.box.lo = Vec3(c[0], c[1], c[2]);
      item.box.hi = Vec3(c[3], c[4], c[5]);
      return item;
    }
    error(n, "a selection must be all, an id, a name, {inside: [...]}, or a list of these; got " +
                 kindOf(n));
    return std::nullopt;
  }

  std::optional<Selection> selection(const YAML::Node& n, int dim) {
    Selection sel;
    sel.mark = markOf(n);
    if (n.IsSequence()) {
      if (n.size() == 0) {
        error(n, "empty selection");
        return std::nullopt;
      }
      bool ok = true;
      for (const YAML::Node& item : n) {
        if (item.IsSequence()) {
          error(item, "a selection list cannot hold another list");
          ok = false;
          continue;
        }
        auto it = selectItem(item, dim);
        if (it) sel.items.push_back(*it);
        ok = ok && it.has_value();
      }
      if (!ok) return std::nullopt;
      return sel;
    }
    auto it = selectItem(n, dim);
    if (!it) return std::nullopt;
    sel.items.push_back(*it);
    return sel;
  }

  std::optional<YPlusSpec> yPlus(const YAML::Node& n) {
    if (!checkKeys(n, {"yplus", "reynolds", "length"}, "a y+ first layer")) return std::nullopt;
    YPlusSpec spec;
    spec.mark = markOf(n);
    bool ok = true;
    const char* keys[] = {"yplus", "reynolds", "length"};
    Expression* into[] = {&spec.yPlus, &spec.reynolds, &spec.length};
    for (int i = 0; i < 3; ++i) {
      if (!n[keys[i]]) {
        error(n, std::string("a y+ first layer needs '") + keys[i] + "'");
        ok = false;
        continue;
      }
      auto e = number(n[keys[i]], keys[i]);
      if (e) *into[i] = *e;
      ok = ok && e.has_value();
    }
    if (!ok) return std::nullopt;
    return spec;
  }

  std::optional<LayerRuleSpec> layers(const YAML::Node& n) {
    LayerRuleSpec spec;
    spec.mark = markOf(n);
    if (n.IsScalar() && n.Scalar() == "none") {
      spec.none = true;
      return spec;
    }
    if (!n.IsMap()) {
      error(n, "layers must be none or a map {first, total, ratio, count, law, into, alpha}, got " +
                   kindOf(n));
      return std::nullopt;
    }
    bool ok = checkKeys(n, {"first", "total", "ratio", "count", "law", "into", "alpha"}, "layers");
    for (auto it = n.begin(); it != n.end(); ++it) {
      if (!it->first.IsScalar()) continue;
      const std::string k = it->first.Scalar();
      const YAML::Node v = it->second;
      if (k == "first" && v.IsMap()) {
        spec.yPlus = yPlus(v);
        ok = ok && spec.yPlus.has_value();
        continue;
      }
      std::optional<Expression>* target = k == "first"   ? &spec.first
                                          : k == "total" ? &spec.total
                                          : k == "ratio" ? &spec.ratio
                                          : k == "count" ? &spec.count
                                          : k == "alpha" ? &spec.alpha
                                                         : nullptr;
      if (target) {
        *target = number(v, k);
        ok = ok && target->has_value();
      } else if (k == "law") {
        std::string s = v.IsScalar() ? v.Scalar() : "";
        if (s == "geometric") spec.law = GrowthLaw::Geometric;
        else if (s == "exponential") spec.law = GrowthLaw::Exponential;
        else if (s == "adaptive") spec.law = GrowthLaw::Adaptive;
        else {
          error(v, "law must be geometric, exponential or adaptive, got " + kindOf(v));
          ok = false;
        }
      } else if (k == "into") {
        spec.intoMark = markOf(v);
        if (v.IsScalar() && v.Scalar() == "both") {
          spec.into = IntoKind::Both;
        } else {
          auto r = v.IsScalar() ? constant(v, "into") : std::nullopt;
          if (!r || *r < 0 || *r != std::floor(*r) || *r > 1e9) {
            if (!v.IsScalar() || r) error(v, "into must be a region id or both, got " + kindOf(v));
            ok = false;
          } else {
            spec.into = IntoKind::Region;
            spec.intoRegion = int(*r);
          }
        }
      }
    }
    if (!ok) return std::nullopt;
    if (!spec.first && !spec.yPlus) {
      error(n, "layers need the first layer thickness 'first' (a number, an expression or "
               "{yplus, reynolds, length})");
      return std::nullopt;
    }
    if (spec.alpha && spec.law != GrowthLaw::Adaptive) {
      error(n, "alpha is only for law: adaptive");
      return std::nullopt;
    }
    return spec;
  }

  // `bc:` one of the boundary types' words.
  std::optional<BoundaryType> boundaryType(const YAML::Node& n) {
    static constexpr BoundaryType kAll[] = {BoundaryType::Wall, BoundaryType::Symmetry, BoundaryType::Inflow,
                                            BoundaryType::Outflow, BoundaryType::Farfield};
    if (n.IsScalar())
      for (BoundaryType t : kAll)
        if (n.Scalar() == nameOf(t)) return t;
    error(n, "bc must be one of wall, symmetry, inflow, outflow, farfield, got " +
                 (n.IsScalar() ? "'" + n.Scalar() + "'" : kindOf(n)));
    return std::nullopt;
  }

  void faceRule(const YAML::Node& n, int index, AttributeFile& out) {
    const size_t before = diag_.errors().size();
    if (!n.IsMap()) {
      error(n, "a face rule must be a map {select, layers, size, bc}, got " + kindOf(n));
      return;
    }
    FaceRule rule;
    rule.index = index;
    rule.mark = markOf(n);
    checkKeys(n, {"select", "layers", "size", "bc"}, "a face rule");
    std::optional<Selection> sel;
    if (!n["select"]) error(n, "a face rule needs 'select'");
    else sel = selection(n["select"], 2);
    if (n["layers"]) rule.layers = layers(n["layers"]);
    if (n["size"]) rule.size = number(n["size"], "size");
    if (n["bc"]) rule.bc = boundaryType(n["bc"]);
    if (!n["layers"] && !n["size"] && !n["bc"]) error(n, "a face rule sets nothing: give layers, size or bc");
    if (diag_.errors().size() != before || !sel) return;
    rule.select = *sel;
    out.faces.push_back(std::move(rule));
  }

  void sizeRule(const YAML::Node& n, int index, int dim, std::vector<SizeRule>& out) {
    const std::string what = std::string("an ") + (dim == 1 ? "edge" : "region") + " rule";
    const size_t before = diag_.errors().size();
    if (!n.IsMap()) {
      error(n, what + " must be a map {select, size}, got " + kindOf(n));
      return;
    }
    SizeRule rule;
    rule.index = index;
    rule.mark = markOf(n);
    checkKeys(n, {"select", "size"}, what);
    std::optional<Selection> sel;
    std::optional<Expression> size;
    if (!n["select"]) error(n, what + " needs 'select'");
    else sel = selection(n["select"], dim);
    if (!n["size"]) error(n, what + " needs 'size'");
    else size = number(n["size"], "size");
    if (diag_.errors().size() != before || !sel || !size) return;
    rule.select = *sel;
    rule.size = *size;
    out.push_back(std::move(rule));
  }

  void thicknessRule(const YAML::Node& n, int index, AttributeFile& out) {
    const size_t before = diag_.errors().size();
    if (!n.IsMap()) {
      error(n, "a thickness rule must be a map {select or faces, elements}, got " + kindOf(n));
      return;
    }
    ThicknessRule rule;
    rule.index = index;
    rule.mark = markOf(n);
    checkKeys(n, {"select", "faces", "elements"}, "a thickness rule");
    std::optional<Selection> sel;
    if (n["select"] && n["faces"]) error(n, "a thickness rule has either select (regions) or faces, not both");
    else if (n["select"]) sel = selection(n["select"], 3);
    else if (n["faces"]) {
      rule.dim = 2;
      sel = selection(n["faces"], 2);
    } else error(n, "a thickness rule needs 'select' (regions) or 'faces'");
    if (!n["elements"]) {
      error(n, "a thickness rule needs 'elements'");
    } else if (auto e = constant(n["elements"], "elements")) {
      if (*e < 1 || *e != std::floor(*e) || *e > 1e6)
        error(n["elements"], "elements must be a whole number >= 1, got '" + n["elements"].Scalar() + "'");
      else rule.elements = int(*e);
    }
    if (diag_.errors().size() != before || !sel) return;
    rule.select = *sel;
    out.thickness.push_back(std::move(rule));
  }

  template <class F>
  void list(const YAML::Node& n, const std::string& what, F each) {
    if (!n.IsSequence()) {
      error(n, what + " must be a list of rules (each starting with '- '), got " + kindOf(n));
      return;
    }
    int i = 0;
    for (const YAML::Node& rule : n) each(rule, i++);
  }

  AttributeFile top(const YAML::Node& root) {
    AttributeFile out;
    out.fileName = file_;
    if (!root.IsMap()) {
      if (root.IsNull()) diag_.error(SourceMark{file_, 0, 0}, "the attribute file is empty");
      else error(root, "an attribute file is a map of size, faces, edges, regions, thickness; got " +
                           kindOf(root));
      return out;
    }
    checkKeys(root, {"size", "faces", "edges", "regions", "thickness"}, "the attribute file");
    if (root["size"]) {
      out.size = number(root["size"], "size");
      if (out.size && !out.size->isConstant()) {
        error(root["size"], "the global size must be a number (use face, edge or region rules "
                            "for sizes that vary in space)");
        out.size.reset();
      }
    }
    if (root["faces"]) list(root["faces"], "faces", [&](const YAML::Node& r, int i) { faceRule(r, i, out); });
    if (root["edges"]) list(root["edges"], "edges", [&](const YAML::Node& r, int i) { sizeRule(r, i, 1, out.edges); });
    if (root["regions"]) list(root["regions"], "regions", [&](const YAML::Node& r, int i) { sizeRule(r, i, 3, out.regions); });
    if (root["thickness"]) list(root["thickness"], "thickness", [&](const YAML::Node& r, int i) { thicknessRule(r, i, out); });
    return out;
  }

 private:
  std::string file_;
  Diagnostics& diag_;
};

}  // namespace

AttributeFile AttributeFile::parse(const std::string& text, const std::string& fileName,
                                   Diagnostics& diag) {
  Reader reader(fileName, diag);
  try {
    YAML::Node root = YAML::Load(text);
    return reader.top(root);
  } catch (const YAML::Exception& e) {
    // A syntax error (or yaml-cpp refusing a construct) is one located error; what was read
    // before it is not trusted.
    SourceMark mark{fileName, e.mark.line >= 0 ? e.mark.line + 1 : 0,
                    e.mark.column >= 0 ? e.mark.column + 1 : 0};
    diag.error(mark, "YAML: " + e.msg);
  }
  AttributeFile empty;
  empty.fileName = fileName;
  return empty;
}

AttributeFile AttributeFile::read(const std::string& path, Diagnostics& diag) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throwInput(path + ": attribute file not found or not readable");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throwInput(path + ": the attribute file is empty");
  return parse(text, path, diag);
}

const char* nameOf(BoundaryType type) {
  switch (type) {
    case BoundaryType::Wall: return "wall";
    case BoundaryType::Symmetry: return "symmetry";
    case BoundaryType::Inflow: return "inflow";
    case BoundaryType::Outflow: return "outflow";
    case BoundaryType::Farfield: return "farfield";
  }
  return "";
}

}  // namespace galm::attrib
