// Model construction (load, fromNativeShape) and identification queries.

#include <cstdlib>

#include <TopoDS_Shape.hxx>

#include "model/ModelImpl.h"

namespace galm::model {

const char* nameOf(FaceType type) {
  switch (type) {
    case FaceType::Boundary: return "boundary";
    case FaceType::Interface: return "interface";
    case FaceType::Embedded: return "embedded";
    case FaceType::Free: return "free";
  }
  return "boundary";
}

Model::Model(std::unique_ptr<ModelImpl> impl) : impl_(std::move(impl)) {}
Model::Model(Model&&) noexcept = default;
Model& Model::operator=(Model&&) noexcept = default;
Model::~Model() = default;

Model Model::load(const std::string& path, const LoadOptions& options) {
  // GALM_READ_IN_PROCESS=1 reads in this process, for a debugger to see the reader.
  const char* inProcess = std::getenv("GALM_READ_IN_PROCESS");
  const bool child = options.readInChild && !(inProcess && std::string(inProcess) == "1");
  return ModelImpl::build(readAndConformInChild(path, options, child), path);
}

Model Model::fromNativeShape(const void* topoDsShape, const LoadOptions& options,
                             const std::string& sourceName) {
  if (topoDsShape == nullptr) throwInput(sourceName + ": no shape (null pointer)");
  const TopoDS_Shape& shape = *static_cast<const TopoDS_Shape*>(topoDsShape);
  if (shape.IsNull()) throwInput(sourceName + ": empty shape");
  return ModelImpl::build(conformShape(shape, {}, options, sourceName), sourceName);
}

const std::string& Model::sourceName() const { return impl_->source; }

const std::vector<std::string>& Model::warnings() const { return impl_->warnings; }

int Model::count(int dim) const {
  GALM_CHECK(dim >= 0 && dim <= 3, "Model::count: dimension " + std::to_string(dim));
  return impl_->maps[dim].Extent();
}

const std::string& Model::name(EntityId e) const {
  impl_->check(e);
  return impl_->names[e.dim][e.tag];
}

const void* Model::nativeShape() const { return &impl_->shape; }

void Model::setName(EntityId e, const std::string& name) {
  impl_->check(e);
  impl_->names[e.dim][e.tag] = name;
}

}  // namespace galm::model
