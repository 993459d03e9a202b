#include "attrib/Report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>

namespace galm::attrib {

namespace {

// A value at the centroid and its range over the other sample points.
struct Range {
  double centre = 0, lo = 0, hi = 0;
  bool valid = false;
};

Range rangeOf(const std::vector<Vec3>& points, const std::function<double(const Vec3&)>& f) {
  Range r;
  for (size_t i = 0; i < points.size(); ++i) {
    double v = f(points[i]);
    if (i == 0) r.centre = r.lo = r.hi = v;
    r.lo = std::min(r.lo, v);
    r.hi = std::max(r.hi, v);
  }
  r.valid = !points.empty();
  return r;
}

std::string text(const Range& r) {
  if (!r.valid) return "-";
  if (r.lo == r.hi) return formatNumber(r.centre);
  return formatNumber(r.centre) + " [" + formatNumber(r.lo) + ".." + formatNumber(r.hi) + "]";
}

std::string json(const Range& r) {
  return "{\"centroid\": " + formatNumber(r.centre) + ", \"min\": " + formatNumber(r.lo) +
         ", \"max\": " + formatNumber(r.hi) + "}";
}

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\', out += c;
    else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else out += c;
  }
  return out + "\"";
}

std::string pad(std::string s, size_t w) {
  if (s.size() < w) s.append(w - s.size(), ' ');
  return s;
}

// The resolved stack at every sample point (the report shows what the layer stage gets).
struct StackRanges {
  Range first, total, ratio, count;
  std::string error;
};

StackRanges stackRanges(const AttributeSet& set, const UseLayers& l, const std::vector<Vec3>& pts) {
  StackRanges out;
  std::vector<LayerStack> stacks;
  try {
    for (const Vec3& p : pts) stacks.push_back(set.stackAt(l, p));
  } catch (const std::exception& e) {
    out.error = e.what();
    return out;
  }
  auto make = [&](auto get) {
    Range r;
    for (size_t i = 0; i < stacks.size(); ++i) {
      double v = get(stacks[i]);
      if (i == 0) r.centre = r.lo = r.hi = v;
      r.lo = std::min(r.lo, v);
      r.hi = std::max(r.hi, v);
    }
    r.valid = !stacks.empty();
    return r;
  };
  out.first = make([](const LayerStack& s) { return s.first; });
  out.total = make([](const LayerStack& s) { return s.total; });
  out.ratio = make([](const LayerStack& s) { return s.ratio; });
  out.count = make([](const LayerStack& s) { return double(s.count); });
  return out;
}

std::string ruleRef(const char* list, int index, const SourceMark& mark) {
  return std::string(list) + "[" + std::to_string(index) + "]:" + std::to_string(mark.line);
}

}  // namespace

std::string reportText(const AttributeSet& set, const model::Model& model) {
  const AttributeFile& file = set.file();
  std::ostringstream out;
  out << "attributes: " << file.fileName << " on " << model.sourceName() << " ("
      << model.count(3) << " regions, " << model.count(2) << " faces, " << model.count(1)
      << " edges)\n";
  out << "global size: "
      << (set.globalSize() ? formatNumber(*set.globalSize()) : "none (galm mesh: --size or diagonal / 40)")
      << "\n";

  out << "\nlayers (values at the face centroid [min..max over its model vertices]; rule "
         "= list[index]:line):\n";
  out << pad("face", 6) << pad("use", 5) << pad("into", 6) << pad("rule", 14) << pad("law", 13)
      << pad("first", 30) << pad("total", 30) << pad("ratio", 30) << "count\n";
  for (int f = 0; f < model.count(2); ++f) {
    std::vector<Vec3> pts = AttributeSet::samplePoints(model, EntityId{2, f});
    for (int s : {-1, 1}) {
      auto r = model.regionOf(FaceUse{f, s});
      if (!r) continue;
      std::string head = pad(std::to_string(f), 6) + pad(s < 0 ? "-1" : "+1", 5) +
                         pad(std::to_string(*r), 6);
      int rule = set.layerRuleOf(FaceUse{f, s});
      const UseLayers* l = set.layersOf(FaceUse{f, s});
      if (!l) {
        out << head << pad(rule >= 0 ? ruleRef("faces", rule, file.faces[rule].mark) : "-", 14)
            << "none\n";
        continue;
      }
      StackRanges st = stackRanges(set, *l, pts);
      out << head << pad(ruleRef("faces", rule, file.faces[rule].mark), 14)
          << pad(nameOf(l->spec.law), 13);
      if (!st.error.empty()) {
        out << "cannot resolve: " << st.error << "\n";
        continue;
      }
      out << pad(text(st.first) + " ", 30) << pad(text(st.total) + " ", 30) << pad(text(st.ratio) + " ", 30)
          << text(st.count) << "\n";
    }
  }
  out << "face uses with layers: " << set.layers().size() << "\n";

  out << "\nsizes per face (face rule, else the smallest region size, else global):\n";
  out << pad("face", 6) << pad("name", 20) << pad("source", 16) << "size\n";
  for (int f = 0; f < model.count(2); ++f) {
    std::vector<Vec3> pts = AttributeSet::samplePoints(model, EntityId{2, f});
    std::string source = "global";
    if (set.faceSizes()[f]) source = ruleRef("faces", set.faceSizes()[f]->rule, file.faces[set.faceSizes()[f]->rule].mark);
    else if (set.faceSizeAt(f, pts[0]) > 0) source = "region";
    std::string value = source == "global"
                            ? (set.globalSize() ? formatNumber(*set.globalSize()) : "default")
                            : text(rangeOf(pts, [&](const Vec3& p) { return set.faceSizeAt(f, p); }));
    std::string name = model.name(EntityId{2, f});
    out << pad(std::to_string(f), 6) << pad(name.empty() ? "-" : name, 20) << pad(source, 16)
        << value << "\n";
  }
  out << "sizes per edge:";
  int edges = 0;
  for (int e = 0; e < model.count(1); ++e)
    if (set.edgeSizes()[e]) {
      auto pts = AttributeSet::samplePoints(model, EntityId{1, e});
      out << (edges++ ? ", " : " ") << "edge " << e << ": "
          << text(rangeOf(pts, [&](const Vec3& p) { return set.edgeSizeAt(e, p); })) << " ("
          << ruleRef("edges", set.edgeSizes()[e]->rule, file.edges[set.edgeSizes()[e]->rule].mark) << ")";
    }
  out << (edges ? "\n" : " none\n");
  out << "sizes per region:";
  int regions = 0;
  for (int r = 0; r < model.count(3); ++r)
    if (set.regionSizes()[r]) {
      auto pts = AttributeSet::samplePoints(model, EntityId{3, r});
      out << (regions++ ? ", " : " ") << "region " << r << ": "
          << text(rangeOf(pts, [&](const Vec3& p) { return set.regionSizes()[r]->size.evaluate(p); }))
          << " (" << ruleRef("regions", set.regionSizes()[r]->rule, file.regions[set.regionSizes()[r]->rule].mark) << ")";
    }
  out << (regions ? "\n" : " none\n");

  out << "\nthickness requests:";
  for (size_t i = 0; i < set.thickness().size(); ++i) {
    const ThicknessRequest& t = set.thickness()[i];
    out << (i ? ", " : " ") << entityWord(t.entity.dim) << " " << t.entity.tag << ": "
        << t.elements << " elements (" << ruleRef("thickness", t.rule, file.thickness[t.rule].mark) << ")";
  }
  out << (set.thickness().empty() ? " none\n" : "\n");
  for (const std::string& w : set.warnings()) out << w << "\n";
  return out.str();
}

std::string reportJson(const AttributeSet& set, const model::Model& model) {
  const AttributeFile& file = set.file();
  std::ostringstream out;
  out << "{\n  \"file\": " << quote(file.fileName) << ",\n  \"model\": " << quote(model.sourceName())
      << ",\n  \"globalSize\": " << (set.globalSize() ? formatNumber(*set.globalSize()) : "null")
      << ",\n  \"layers\": [";
  for (size_t i = 0; i < set.layers().size(); ++i) {
    const UseLayers& l = set.layers()[i];
    auto pts = AttributeSet::samplePoints(model, EntityId{2, l.use.face});
    StackRanges st = stackRanges(set, l, pts);
    out << (i ? ",\n" : "\n") << "    {\"face\": " << l.use.face << ", \"side\": " << l.use.side
        << ", \"region\": " << l.region << ", \"rule\": " << l.rule
        << ", \"line\": " << file.faces[l.rule].mark.line << ", \"law\": " << quote(nameOf(l.spec.law));
    if (st.error.empty())
      out << ", \"first\": " << json(st.first) << ", \"total\": " << json(st.total)
          << ", \"ratio\": " << json(st.ratio) << ", \"count\": " << json(st.count) << "}";
    else
      out << ", \"error\": " << quote(st.error) << "}";
  }
  out << "\n  ],\n  \"faceSizes\": [";
  bool firstItem = true;
  for (int f = 0; f < model.count(2); ++f) {
    auto pts = AttributeSet::samplePoints(model, EntityId{2, f});
    if (!(set.faceSizeAt(f, pts[0]) > 0)) continue;
    out << (firstItem ? "\n" : ",\n") << "    {\"face\": " << f << ", \"rule\": "
        << (set.faceSizes()[f] ? set.faceSizes()[f]->rule : -1) << ", \"size\": "
        << json(rangeOf(pts, [&](const Vec3& p) { return set.faceSizeAt(f, p); })) << "}";
    firstItem = false;
  }
  out << "\n  ],\n  \"edgeSizes\": [";
  firstItem = true;
  for (int e = 0; e < model.count(1); ++e) {
    if (!set.edgeSizes()[e]) continue;
    auto pts = AttributeSet::samplePoints(model, EntityId{1, e});
    out << (firstItem ? "\n" : ",\n") << "    {\"edge\": " << e << ", \"rule\": " << set.edgeSizes()[e]->rule
        << ", \"size\": " << json(rangeOf(pts, [&](const Vec3& p) { return set.edgeSizeAt(e, p); })) << "}";
    firstItem = false;
  }
  out << "\n  ],\n  \"regionSizes\": [";
  firstItem = true;
  for (int r = 0; r < model.count(3); ++r) {
    if (!set.regionSizes()[r]) continue;
    auto pts = AttributeSet::samplePoints(model, EntityId{3, r});
    out << (firstItem ? "\n" : ",\n") << "    {\"region\": " << r << ", \"rule\": " << set.regionSizes()[r]->rule
        << ", \"size\": " << json(rangeOf(pts, [&](const Vec3& p) { return set.regionSizes()[r]->size.evaluate(p); }))
        << "}";
    firstItem = false;
  }
  out << "\n  ],\n  \"thickness\": [";
  for (size_t i = 0; i < set.thickness().size(); ++i) {
    const ThicknessRequest& t = set.thickness()[i];
    out << (i ? ",\n" : "\n") << "    {\"" << entityWord(t.entity.dim) << "\": " << t.entity.tag
        << ", \"elements\": " << t.elements << ", \"rule\": " << t.rule << "}";
  }
  out << "\n  ],\n  \"warnings\": [";
  for (size_t i = 0; i < set.warnings().size(); ++i)
    out << (i ? ", " : "") << quote(set.warnings()[i]);
  out << "]\n}\n";
  return out.str();
}

}  // namespace galm::attrib
