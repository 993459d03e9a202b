// Centres of mass, with the same OCCT computation (BRepGProp) that Gmsh's
// occ::getCenterOfMass uses on the same shape: the surface mesher matches Gmsh's entities
// to the model's by it.
#include <BRepGProp.hxx>
#include <BRep_Tool.hxx>
#include <GProp_GProps.hxx>
#include <TopoDS.hxx>

#include "model/ModelImpl.h"
#include "model/OccConvert.h"

namespace galm::model {

Vec3 Model::centroid(EntityId e) const {
  const TopoDS_Shape& s = impl_->shapeOf(e);
  try {
    if (e.dim == 0) return occ::toVec(BRep_Tool::Pnt(TopoDS::Vertex(s)));
    GProp_GProps props;
    if (e.dim == 1) {
      if (impl_->edges[e.tag].degenerated) return vertexPoint(boundary(e).front());
      BRepGProp::LinearProperties(s, props);
    } else if (e.dim == 2) {
      BRepGProp::SurfaceProperties(s, props);
    } else {
      BRepGProp::VolumeProperties(s, props);
    }
    return occ::toVec(props.CentreOfMass());
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, impl_->source, "centroid of " + toString(e));
  }
}

}  // namespace galm::model
