// writeMsh (MshFile.h): MSH 4.1, binary or text, written by galm. The layout is that of
// Gmsh's own writer (Gmsh's manual, "MSH file format"): binary files keep the section
// headers and the $MeshFormat/$PhysicalNames/$ElementData headers in text, and every other
// number in native byte order (int: 4 bytes, size_t and double: 8), with a line break
// before each $End line.
#include <algorithm>
#include <array>
#include <charconv>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "common/AtomicFile.h"
#include "common/Error.h"
#include "common/Parallel.h"
#include "surface/MshFile.h"

namespace galm::surface {

namespace {

using mesh::Entity;
using mesh::Topo;

// The section that records the CAD file (MSH readers skip sections they do not know).
constexpr const char* kModelSection = "$GalmModel";
constexpr const char* kModelSectionEnd = "$EndGalmModel";

// Items per parallel piece of the node and element sections: large enough that a piece's
// buffer amortises its task, small enough that both cores get work on a small mesh.
constexpr size_t kPieceItems = 32768;
// Pieces encoded (and held in memory) before they are written: bounds the output buffer.
constexpr size_t kPiecesPerBatch = 64;

// Gmsh element type numbers (MSH format): point 15, line 1, triangle 2, quad 3, tet 4,
// prism 6, pyramid 7.
int gmshType(Topo t) {
  switch (t) {
    case Topo::Vertex: return 15;
    case Topo::Edge: return 1;
    case Topo::Triangle: return 2;
    case Topo::Quad: return 3;
    case Topo::Tet: return 4;
    case Topo::Prism: return 6;
    case Topo::Pyramid: return 7;
  }
  return 0;
}

std::string nameOr(const std::vector<std::string>& names, int tag, const char* prefix) {
  std::string name = tag < int(names.size()) && !names[tag].empty() ? names[tag] : prefix + std::to_string(tag);
  std::replace(name.begin(), name.end(), '"', '\'');  // a name is quoted in the file
  std::replace(name.begin(), name.end(), '\n', ' ');
  return name;
}

// Appends numbers in the file's encoding: raw bytes, or text tokens separated by spaces
// with endLine() closing a line.
class Encoder {
 public:
  Encoder(std::string& out, bool binary) : out_(out), binary_(binary) {}
  void size(size_t v) { binary_ ? raw(v) : integer(v); }
  void i32(int v) { binary_ ? raw(v) : integer(v); }
  void f64(double v) {
    if (binary_) return raw(v);
    token(v);  // the shortest form that reads back exactly
  }
  void endLine() {
    if (binary_) return;
    if (!out_.empty() && out_.back() == ' ') out_.back() = '\n';
    else out_.push_back('\n');
  }

 private:
  template <class T>
  void raw(T v) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &v, sizeof(T));
    out_.append(bytes, sizeof(T));
  }
  template <class T>
  void integer(T v) {
    token(v);
  }
  // Formats straight into the output (no temporary buffer), then a space.
  template <class T>
  void token(T v) {
    const size_t at = out_.size();
    out_.resize(at + 32);
    char* end = std::to_chars(out_.data() + at, out_.data() + at + 31, v).ptr;
    *end++ = ' ';
    out_.resize(size_t(end - out_.data()));
  }
  std::string& out_;
  bool binary_;
};

// One block of the $Nodes or $Elements section: the items classified on one model entity
// (and, for elements, of one type).
struct Block {
  EntityId on;
  int type = 0;                 // Gmsh element type (elements only)
  std::vector<Entity> items;    // vertices or elements, in index order
  size_t firstTag = 0;          // tag of items[0]
};

// What is written, in file order: text pieces produced in parallel, then concatenated.
class PieceList {
 public:
  void add(std::function<void(std::string&)> encode) { pieces_.push_back(std::move(encode)); }
  void text(std::string s) {
    add([s = std::move(s)](std::string& out) { out += s; });
  }
  // Encodes the pieces in parallel batches and appends each batch to `file` in order.
  void write(std::ofstream& file) {
    for (size_t first = 0; first < pieces_.size(); first += kPiecesPerBatch) {
      const size_t n = std::min(kPiecesPerBatch, pieces_.size() - first);
      std::vector<std::string> out(n);
      parallelFor(n, 1, [&](size_t i) { pieces_[first + i](out[i]); });
      for (const std::string& s : out) file.write(s.data(), std::streamsize(s.size()));
    }
  }

 private:
  std::vector<std::function<void(std::string&)>> pieces_;
};

// The blocks of items (vertices: by entity; elements: by entity then type), in the order
// of (entity, type) and, within a block, of the items' indices.
std::vector<Block> makeBlocks(const mesh::Mesh& m, const std::vector<Entity>& items, bool byType) {
  // Dense (dim, tag, topo) -> block slot; model tags are small and dense.
  std::array<int, 4> maxTag{-1, -1, -1, -1};
  for (Entity e : items) {
    const EntityId on = m.classification(e);
    maxTag[on.dim] = std::max(maxTag[on.dim], on.tag);
  }
  std::array<std::vector<int>, 4> slot;
  for (int d = 0; d < 4; ++d) slot[d].assign(size_t(maxTag[d] + 1) * mesh::kTopoCount, -1);
  std::vector<Block> blocks;
  for (Entity e : items) {
    const EntityId on = m.classification(e);
    int& s = slot[on.dim][size_t(on.tag) * mesh::kTopoCount + (byType ? int(e.topo) : 0)];
    if (s < 0) {
      s = int(blocks.size());
      blocks.push_back(Block{on, byType ? gmshType(e.topo) : 0, {}, 0});
    }
    blocks[s].items.push_back(e);
  }
  std::sort(blocks.begin(), blocks.end(), [](const Block& a, const Block& b) {
    return std::tie(a.on, a.type) < std::tie(b.on, b.type);
  });
  return blocks;
}

using Box = std::array<double, 6>;  // min x y z, max x y z

void extend(Box& box, const Vec3& x) {
  for (int k = 0; k < 3; ++k) box[k] = std::min(box[k], x[k]), box[3 + k] = std::max(box[3 + k], x[k]);
}

}  // namespace

void writeMsh(const mesh::Mesh& m, const PhysicalNames& names, const std::string& path,
              const std::vector<int>& layerOfTet, const std::string& modelPath,
              const std::vector<int>& layerOfPrism, MshEncoding encoding) {
  if (modelPath.find('\n') != std::string::npos) throwInput(path + ": the model path has a line break");
  const bool binary = encoding == MshEncoding::Binary;
  AtomicFile file(path);

  // Nodes are numbered in vertex index order; elements are what carries a classification
  // of their own dimension (points on model vertices, edges on model edges, triangles and
  // quads on model faces) and every volume element.
  std::vector<size_t> nodeOfVertex(size_t(m.capacity(Topo::Vertex)), 0);
  const std::vector<Entity> vertices = m.entities(0);
  for (size_t i = 0; i < vertices.size(); ++i) nodeOfVertex[size_t(vertices[i].index)] = i + 1;
  std::vector<Entity> elements;
  for (int d = 0; d <= 2; ++d)
    for (Entity e : m.entities(d))
      if (m.classification(e).dim == d) elements.push_back(e);
  {
    const std::vector<Entity> cells = m.entities(3);
    elements.insert(elements.end(), cells.begin(), cells.end());
  }
  const std::vector<Block> nodeBlocks = makeBlocks(m, vertices, false);
  std::vector<Block> elementBlocks = makeBlocks(m, elements, true);
  size_t nextTag = 1;
  for (Block& b : elementBlocks) b.firstTag = nextTag, nextTag += b.items.size();

  // The entities: everything a node or element is classified on, with its bounding box.
  std::vector<EntityId> used;
  for (const Block& b : nodeBlocks) used.push_back(b.on);
  for (const Block& b : elementBlocks) used.push_back(b.on);
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<Box> boxes(used.size(), Box{inf, inf, inf, -inf, -inf, -inf});
  auto boxOf = [&](EntityId id) -> Box& {
    return boxes[size_t(std::lower_bound(used.begin(), used.end(), id) - used.begin())];
  };
  for (const Block& b : nodeBlocks) {
    Box& box = boxOf(b.on);
    for (Entity v : b.items) extend(box, m.point(v));
  }
  for (const Block& b : elementBlocks) {
    Box& box = boxOf(b.on);
    for (Entity e : b.items)
      for (Entity v : m.vertices(e)) extend(box, m.point(v));
  }
  for (Box& box : boxes)
    if (box[0] > box[3]) box = Box{0, 0, 0, 0, 0, 0};

  PieceList pieces;
  pieces.text(std::string("$MeshFormat\n4.1 ") + (binary ? "1" : "0") + " 8\n");
  if (binary) {
    const int one = 1;  // tells the reader the byte order
    pieces.text(std::string(reinterpret_cast<const char*>(&one), sizeof one) + "\n");
  }
  pieces.text("$EndMeshFormat\n");

  // Physical groups: one per model face and region, tag = entity tag, named after the CAD.
  {
    std::string text;
    int count = 0;
    for (const EntityId& id : used) {
      if (id.dim < 2) continue;
      ++count;
      text += std::to_string(id.dim) + " " + std::to_string(id.tag + 1) + " \"" +
              nameOr(id.dim == 2 ? names.faces : names.regions, id.tag, id.dim == 2 ? "face_" : "region_") + "\"\n";
    }
    pieces.text("$PhysicalNames\n" + std::to_string(count) + "\n" + text + "$EndPhysicalNames\n");
  }

  pieces.add([&](std::string& out) {
    out += "$Entities\n";
    Encoder enc(out, binary);
    std::array<size_t, 4> perDim{0, 0, 0, 0};
    for (const EntityId& id : used) ++perDim[id.dim];
    for (size_t n : perDim) enc.size(n);
    enc.endLine();
    for (size_t i = 0; i < used.size(); ++i) {
      const EntityId id = used[i];
      enc.i32(id.tag + 1);
      for (int k = 0; k < (id.dim == 0 ? 3 : 6); ++k) enc.f64(boxes[i][k]);
      enc.size(id.dim >= 2 ? 1 : 0);  // physical tags
      if (id.dim >= 2) enc.i32(id.tag + 1);
      if (id.dim > 0) enc.size(0);  // bounding entities: none (discrete entities)
      enc.endLine();
    }
    out += binary ? "\n$EndEntities\n" : "$EndEntities\n";
  });

  // $Nodes: per block its header, the node tags, then the coordinates with the parameters
  // on model edges (u) and faces (u, v).
  pieces.add([&](std::string& out) {
    out += "$Nodes\n";
    Encoder enc(out, binary);
    enc.size(nodeBlocks.size());
    enc.size(vertices.size());
    enc.size(vertices.empty() ? 0 : 1);
    enc.size(vertices.size());
    enc.endLine();
  });
  for (const Block& b : nodeBlocks) {
    pieces.add([&](std::string& out) {
      Encoder enc(out, binary);
      enc.i32(b.on.dim);
      enc.i32(b.on.tag + 1);
      enc.i32(b.on.dim == 1 || b.on.dim == 2 ? 1 : 0);
      enc.size(b.items.size());
      enc.endLine();
    });
    for (size_t first = 0; first < b.items.size(); first += kPieceItems)
      pieces.add([&, first](std::string& out) {
        Encoder enc(out, binary);
        const size_t end = std::min(b.items.size(), first + kPieceItems);
        for (size_t i = first; i < end; ++i) {
          enc.size(nodeOfVertex[size_t(b.items[i].index)]);
          enc.endLine();
        }
      });
    for (size_t first = 0; first < b.items.size(); first += kPieceItems)
      pieces.add([&, first](std::string& out) {
        Encoder enc(out, binary);
        const size_t end = std::min(b.items.size(), first + kPieceItems);
        for (size_t i = first; i < end; ++i) {
          const Entity v = b.items[i];
          for (int k = 0; k < 3; ++k) enc.f64(m.point(v)[k]);
          const int parameters = b.on.dim == 1 || b.on.dim == 2 ? b.on.dim : 0;  // as in the header
          for (int k = 0; k < parameters; ++k) enc.f64(m.param(v)[k]);
          enc.endLine();
        }
      });
  }
  pieces.text(binary ? "\n$EndNodes\n" : "$EndNodes\n");

  // $Elements: per block its header, then each element's tag and node tags.
  pieces.add([&](std::string& out) {
    out += "$Elements\n";
    Encoder enc(out, binary);
    enc.size(elementBlocks.size());
    enc.size(elements.size());
    enc.size(elements.empty() ? 0 : 1);
    enc.size(elements.size());
    enc.endLine();
  });
  for (const Block& b : elementBlocks) {
    pieces.add([&](std::string& out) {
      Encoder enc(out, binary);
      enc.i32(b.on.dim);
      enc.i32(b.on.tag + 1);
      enc.i32(b.type);
      enc.size(b.items.size());
      enc.endLine();
    });
    for (size_t first = 0; first < b.items.size(); first += kPieceItems)
      pieces.add([&, first](std::string& out) {
        Encoder enc(out, binary);
        const size_t end = std::min(b.items.size(), first + kPieceItems);
        for (size_t i = first; i < end; ++i) {
          enc.size(b.firstTag + i);
          for (Entity v : m.vertices(b.items[i])) enc.size(nodeOfVertex[size_t(v.index)]);
          enc.endLine();
        }
      });
  }
  pieces.text(binary ? "\n$EndElements\n" : "$EndElements\n");

  // $ElementData "layer": one value per volume element (-1 outside the layers).
  if (!layerOfTet.empty() || !layerOfPrism.empty()) {
    const size_t cells = size_t(m.countDim(3));
    pieces.text("$ElementData\n1\n\"layer\"\n1\n0\n3\n0\n1\n" + std::to_string(cells) + "\n");
    for (const Block& b : elementBlocks) {
      if (b.on.dim != 3) continue;
      for (size_t first = 0; first < b.items.size(); first += kPieceItems)
        pieces.add([&, first](std::string& out) {
          Encoder enc(out, binary);
          const size_t end = std::min(b.items.size(), first + kPieceItems);
          for (size_t i = first; i < end; ++i) {
            const Entity e = b.items[i];
            const std::vector<int>* of = e.topo == Topo::Tet ? &layerOfTet : e.topo == Topo::Prism ? &layerOfPrism : nullptr;
            const int layer = of && size_t(e.index) < of->size() ? (*of)[size_t(e.index)] : -1;
            enc.i32(int(b.firstTag + i));  // element data tags are 4-byte ints in binary files
            enc.f64(double(layer));
            enc.endLine();
          }
        });
    }
    pieces.text(binary ? "\n$EndElementData\n" : "$EndElementData\n");
  }
  if (!modelPath.empty()) pieces.text(std::string(kModelSection) + "\n" + modelPath + "\n" + kModelSectionEnd + "\n");

  std::ofstream out(file.tempPath(), std::ios::binary | std::ios::trunc);
  if (!out) throwInput(path + ": cannot write");
  pieces.write(out);
  out.flush();
  if (!out) throwInput(path + ": writing failed (disk full?)");
  out.close();
  file.commit();
}

}  // namespace galm::surface
