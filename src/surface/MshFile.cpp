#include "surface/MshFile.h"

#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "common/AtomicFile.h"
#include "common/Error.h"
#include "surface/GmshNodes.h"
#include "surface/GmshSession.h"

namespace galm::surface {

namespace {

// The section that records the CAD file (MSH readers skip sections they do not know).
constexpr const char* kModelSection = "$GalmModel";
constexpr const char* kModelSectionEnd = "$EndGalmModel";

// Gmsh element type numbers (MSH format): line 1, triangle 2, tet 4, prism 6, pyramid 7, point 15.
int gmshType(mesh::Topo t) {
  switch (t) {
    case mesh::Topo::Vertex: return 15;
    case mesh::Topo::Edge: return 1;
    case mesh::Topo::Triangle: return 2;
    case mesh::Topo::Quad: return 3;
    case mesh::Topo::Tet: return 4;
    case mesh::Topo::Prism: return 6;
    case mesh::Topo::Pyramid: return 7;
  }
  return 0;
}

std::string nameOr(const std::vector<std::string>& names, int tag, const char* prefix) {
  if (tag < int(names.size()) && !names[tag].empty()) return names[tag];
  return std::string(prefix) + std::to_string(tag);
}

}  // namespace

void writeMsh(const mesh::Mesh& m, const PhysicalNames& names, const std::string& path,
              const std::vector<int>& layerOfTet, const std::string& modelPath,
              const std::vector<int>& layerOfPrism) {
  using mesh::Entity;
  AtomicFile file(path);
  GmshSession session;
  gmsh::model::add("galm");

  // Discrete entities for every model entity that something is classified on.
  std::set<EntityId> used;
  for (int d = 0; d <= 3; ++d)
    for (Entity e : m.entities(d)) used.insert(m.classification(e));
  for (const EntityId& id : used) gmsh::model::addDiscreteEntity(id.dim, id.tag + 1);

  // Nodes grouped by their model entity, numbered compactly in index order.
  std::vector<size_t> nodeOfVertex(m.capacity(mesh::Topo::Vertex), 0);
  std::map<EntityId, std::vector<Entity>> verticesOn;
  for (Entity v : m.entities(0)) verticesOn[m.classification(v)].push_back(v);
  size_t next = 1;
  for (Entity v : m.entities(0)) nodeOfVertex[v.index] = next++;
  for (auto& [id, vs] : verticesOn) {
    std::vector<size_t> tags;
    std::vector<double> xyz, par;
    for (Entity v : vs) {
      tags.push_back(nodeOfVertex[v.index]);
      for (int k = 0; k < 3; ++k) xyz.push_back(m.point(v)[k]);
      if (id.dim == 1) par.push_back(m.param(v)[0]);
      if (id.dim == 2) par.insert(par.end(), {m.param(v)[0], m.param(v)[1]});
    }
    gmsh::model::mesh::addNodes(id.dim, id.tag + 1, tags, xyz, par);
  }

  // Elements: triangles on model faces, edges on model edges, points on model vertices and
  // every volume element, each block on its model entity.
  size_t nextElement = 1;
  struct Block {
    std::vector<size_t> nodes;
    std::vector<Entity> elements;
  };
  std::map<std::pair<EntityId, int>, Block> blocks;  // (entity, type) -> nodes, elements
  auto addElement = [&](Entity e) {
    EntityId on = m.classification(e);
    Block& block = blocks[{on, gmshType(e.topo)}];
    for (Entity v : m.vertices(e)) block.nodes.push_back(nodeOfVertex[v.index]);
    block.elements.push_back(e);
  };
  for (Entity v : m.entities(0))
    if (m.classification(v).dim == 0) addElement(v);
  for (Entity e : m.entities(1))
    if (m.classification(e).dim == 1) addElement(e);
  for (Entity f : m.entities(2))
    if (m.classification(f).dim == 2) addElement(f);
  for (Entity r : m.entities(3)) addElement(r);
  // The layer index of every volume element, keyed by its element tag.
  std::vector<size_t> layerTags;
  std::vector<double> layerValues;
  for (auto& [key, block] : blocks) {
    int type = key.second;
    std::vector<size_t> tags(block.elements.size());
    for (size_t i = 0; i < tags.size(); ++i) {
      tags[i] = nextElement++;
      const Entity e = block.elements[i];
      if ((layerOfTet.empty() && layerOfPrism.empty()) || e.dim() != 3) continue;
      layerTags.push_back(tags[i]);
      const std::vector<int>& of = e.topo == mesh::Topo::Prism ? layerOfPrism : layerOfTet;
      layerValues.push_back((e.topo == mesh::Topo::Tet || e.topo == mesh::Topo::Prism) && e.index < int32_t(of.size())
                                ? double(of[e.index])
                                : -1.0);
    }
    gmsh::model::mesh::addElementsByType(key.first.tag + 1, type, tags, block.nodes);
  }

  for (const EntityId& id : used) {
    if (id.dim == 2) {
      gmsh::model::addPhysicalGroup(2, {id.tag + 1}, id.tag + 1);
      gmsh::model::setPhysicalName(2, id.tag + 1, nameOr(names.faces, id.tag, "face_"));
    } else if (id.dim == 3) {
      gmsh::model::addPhysicalGroup(3, {id.tag + 1}, id.tag + 1);
      gmsh::model::setPhysicalName(3, id.tag + 1, nameOr(names.regions, id.tag, "region_"));
    }
  }
  gmsh::option::setNumber("Mesh.MshFileVersion", 4.1);
  gmsh::option::setNumber("Mesh.Binary", 0);
  // Save the edges on model edges and the points on model vertices too (they carry no
  // physical group): the file then keeps galm's full classification and reads back exactly.
  gmsh::option::setNumber("Mesh.SaveAll", 1);
  // Parametric coordinates too, so that a mesh read back keeps its vertices' parameters on
  // their model edges and faces (galm thicken moves vertices along them).
  gmsh::option::setNumber("Mesh.SaveParametric", 1);
  gmsh::write(file.tempPath());
  session.throwIfGmshFailed(path + ": writing MSH");
  if (!std::filesystem::exists(file.tempPath()))
    throwInput(path + ": Gmsh did not write the file");
  if (!layerTags.empty()) {
    // A model-based view appended to the same file: only its $ElementData block (no second
    // copy of the mesh), so any MSH 4.1 reader sees one mesh with a "layer" field.
    const int view = gmsh::view::add("layer");
    gmsh::view::addHomogeneousModelData(view, 0, "galm", "ElementData", layerTags, layerValues,
                                        0.0, 1);
    // Gmsh's options outlive the session: put back what was there.
    double saveMesh = 1, saveMatrices = 1;
    gmsh::option::getNumber("PostProcessing.SaveMesh", saveMesh);
    gmsh::option::getNumber("PostProcessing.SaveInterpolationMatrices", saveMatrices);
    gmsh::option::setNumber("PostProcessing.SaveMesh", 0);
    gmsh::option::setNumber("PostProcessing.SaveInterpolationMatrices", 0);
    gmsh::view::write(view, file.tempPath(), true);
    gmsh::option::setNumber("PostProcessing.SaveMesh", saveMesh);
    gmsh::option::setNumber("PostProcessing.SaveInterpolationMatrices", saveMatrices);
    session.throwIfGmshFailed(path + ": writing the layer data");
  }
  if (!modelPath.empty()) {
    if (modelPath.find('\n') != std::string::npos) throwInput(path + ": the model path has a line break");
    std::ofstream tail(file.tempPath(), std::ios::app);
    tail << kModelSection << "\n" << modelPath << "\n" << kModelSectionEnd << "\n";
    if (!tail.flush()) throwInput(path + ": writing the model path failed");
  }
  file.commit();
}

namespace {

// The $GalmModel section, which writeMsh appends last: found in the file's last bytes.
std::string recordedModel(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  const std::streamoff tail = std::min<std::streamoff>(size, 8192);
  in.seekg(size - tail);
  std::string text(size_t(tail), '\0');
  in.read(text.data(), tail);
  const size_t begin = text.rfind(std::string(kModelSection) + "\n");
  if (begin == std::string::npos) return {};
  const size_t start = begin + std::string(kModelSection).size() + 1;
  const size_t end = text.find("\n" + std::string(kModelSectionEnd), start);
  if (end == std::string::npos) return {};
  return text.substr(start, end - start);
}

}  // namespace

MshContents readMsh(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throwInput(path + ": file not found");
  if (std::filesystem::file_size(path, ec) == 0) throwInput(path + ": empty file");
  GmshSession session;
  try {
    gmsh::open(path);
    session.throwIfGmshFailed(path);
  } catch (const Error& e) {
    throwInput(std::string(e.what()));
  } catch (const std::exception& e) {
    throwInput(path + ": cannot read mesh: " + e.what());
  } catch (...) {
    // Gmsh's MSH parser throws non-standard objects on some corrupt files.
    std::string last;
    gmsh::logger::getLastError(last);
    throwInput(path + ": cannot read mesh (corrupt or not an MSH file)" +
               (last.empty() ? std::string() : ": " + last));
  }

  MshContents out;
  out.modelPath = recordedModel(path);
  mesh::Mesh& m = out.mesh;
  std::vector<mesh::Entity> vertexOfNode;
  std::map<size_t, mesh::Entity> cellOfElement;  // element tag -> tet or prism (for element data)
  for (int dim = 0; dim <= 3; ++dim) {
    gmsh::vectorpair ents;
    gmsh::model::getEntities(ents, dim);
    for (auto& [d, tag] : ents) copyEntityNodes(d, tag, EntityId{d, tag - 1}, m, vertexOfNode);
  }
  for (int dim = 1; dim <= 3; ++dim) {
    gmsh::vectorpair ents;
    gmsh::model::getEntities(ents, dim);
    for (auto& [d, tag] : ents) {
      std::vector<int> types;
      std::vector<std::vector<size_t>> elems, nodes;
      gmsh::model::mesh::getElements(types, elems, nodes, d, tag);
      for (size_t k = 0; k < types.size(); ++k) {
        mesh::Topo topo;
        int n;
        switch (types[k]) {
          case 1: topo = mesh::Topo::Edge, n = 2; break;
          case 15: continue;  // points on model vertices: the nodes already say it
          case 2: topo = mesh::Topo::Triangle, n = 3; break;
          case 3: topo = mesh::Topo::Quad, n = 4; break;
          case 4: topo = mesh::Topo::Tet, n = 4; break;
          case 6: topo = mesh::Topo::Prism, n = 6; break;
          case 7: topo = mesh::Topo::Pyramid, n = 5; break;
          default:
            throwInput(path + ": element type " + std::to_string(types[k]) +
                       " is not supported (linear triangles, quads, tets, prisms, pyramids only)");
        }
        for (size_t i = 0; i + n <= nodes[k].size(); i += n) {
          mesh::Entity vs[6];
          for (int j = 0; j < n; ++j) {
            size_t node = nodes[k][i + j];
            if (node >= vertexOfNode.size() || !vertexOfNode[node].valid())
              throwInput(path + ": element refers to missing node " + std::to_string(node));
            vs[j] = vertexOfNode[node];
          }
          const mesh::Entity e =
              m.buildEntity(topo, EntityId{d, tag - 1}, std::span<const mesh::Entity>(vs, n));
          if (topo == mesh::Topo::Tet || topo == mesh::Topo::Prism) cellOfElement[elems[k][i / n]] = e;
        }
      }
    }
  }
  gmsh::vectorpair groups;
  gmsh::model::getPhysicalGroups(groups);
  for (auto& [d, ptag] : groups) {
    std::string name;
    gmsh::model::getPhysicalName(d, ptag, name);
    std::vector<int> ents;
    gmsh::model::getEntitiesForPhysicalGroup(d, ptag, ents);
    auto& list = d == 2 ? out.names.faces : out.names.regions;
    if (d != 2 && d != 3) continue;
    for (int e : ents) {
      if (e - 1 >= int(list.size())) list.resize(e);
      list[e - 1] = name;
    }
  }
  // The "layer" element data written by writeMsh (a view named "layer"), if any.
  std::vector<int> views;
  gmsh::view::getTags(views);
  for (int view : views) {
    std::string name;
    gmsh::option::getString("View[" + std::to_string(gmsh::view::getIndex(view)) + "].Name", name);
    if (name != "layer") continue;
    std::string type;
    std::vector<size_t> tags;
    std::vector<std::vector<double>> data;
    double time = 0;
    int components = 0;
    gmsh::view::getModelData(view, 0, type, tags, data, time, components);
    if (type != "ElementData") continue;
    out.layerOfTet.assign(m.capacity(mesh::Topo::Tet), -1);
    if (m.count(mesh::Topo::Prism) > 0) out.layerOfPrism.assign(m.capacity(mesh::Topo::Prism), -1);
    for (size_t i = 0; i < tags.size() && i < data.size(); ++i) {
      auto it = cellOfElement.find(tags[i]);
      if (it != cellOfElement.end() && !data[i].empty())
        (it->second.topo == mesh::Topo::Prism ? out.layerOfPrism : out.layerOfTet)[it->second.index] =
            int(std::lround(data[i][0]));
    }
    break;
  }
  return out;
}

}  // namespace galm::surface
