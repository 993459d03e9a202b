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

// The section that records the CAD file (see MshWriter.cpp).
constexpr const char* kModelSection = "$GalmModel";
constexpr const char* kModelSectionEnd = "$EndGalmModel";

}  // namespace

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
