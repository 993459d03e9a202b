// Reading CAD files into one OCCT shape with the names the file gives its solids and faces.
// STEP and IGES go through XCAF documents (the plain readers drop product and entity names,
// which attribute files select by); BREP has no names.

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <mutex>

#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <IGESCAFControl_Reader.hxx>
#include <IGESControl_Reader.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_Printer.hxx>
#include <Interface_Static.hxx>
#include <STEPCAFControl_Reader.hxx>
#include <STEPControl_Reader.hxx>
#include <Standard_Failure.hxx>
#include <TCollection_AsciiString.hxx>
#include <TDF_Label.hxx>
#include <TDF_LabelSequence.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>

#include "model/ModelImpl.h"

namespace galm::model {

void rethrowOcc(const Standard_Failure& failure, const std::string& source,
                const std::string& what) {
  std::string msg = failure.GetMessageString() ? failure.GetMessageString() : "";
  std::string type = failure.DynamicType() ? failure.DynamicType()->Name() : "Standard_Failure";
  throwInput(source + ": " + what + ": OCCT " + type + (msg.empty() ? "" : " (" + msg + ")"));
}

namespace {

enum class Format { Step, Iges, Brep };

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

Format formatOf(const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext == ".step" || ext == ".stp") return Format::Step;
  if (ext == ".iges" || ext == ".igs") return Format::Iges;
  if (ext == ".brep" || ext == ".brp") return Format::Brep;
  throwInput(path + ": unknown file extension '" + ext +
             "' (expected .step, .stp, .iges, .igs, .brep or .brp)");
}

// Names that OCCT or exporters invent carry no information for attribute files.
std::string labelName(const TDF_Label& label) {
  Handle(TDataStd_Name) attr;
  if (!label.FindAttribute(TDataStd_Name::GetID(), attr)) return {};
  TCollection_AsciiString ascii(attr->Get());
  std::string name = ascii.ToCString();
  if (name.rfind("=>", 0) == 0) return {};
  return name;
}

// Walks the XCAF label tree and builds the compound itself, so the located shapes recorded
// with names are exactly the ones in the compound (the same TShape and TopLoc_Location).
class XcafCollector {
 public:
  explicit XcafCollector(ReadResult& out) : out_(out) { builder_.MakeCompound(compound_); }

  void collect(const TDF_Label& label, const TopLoc_Location& location, std::string name) {
    TDF_Label referred = label;
    TopLoc_Location loc = location;
    if (XCAFDoc_ShapeTool::IsReference(label)) {
      XCAFDoc_ShapeTool::GetReferredShape(label, referred);
      loc = location * XCAFDoc_ShapeTool::GetLocation(label);
      // The product name (shared by all instances) is what a user sees in the CAD tree;
      // the instance name is the fallback.
      std::string productName = labelName(referred);
      std::string instanceName = labelName(label);
      name = !productName.empty() ? productName : !instanceName.empty() ? instanceName : name;
    } else {
      std::string own = labelName(label);
      if (!own.empty()) name = own;
    }
    if (XCAFDoc_ShapeTool::IsAssembly(referred)) {
      TDF_LabelSequence components;
      XCAFDoc_ShapeTool::GetComponents(referred, components);
      for (int i = 1; i <= components.Length(); ++i) collect(components.Value(i), loc, name);
      return;
    }
    TopoDS_Shape shape = XCAFDoc_ShapeTool::GetShape(referred);
    if (shape.IsNull()) return;
    shape = shape.Moved(loc);
    builder_.Add(compound_, shape);
    ++count_;
    if (!name.empty()) out_.names.push_back({shape, name});
    TDF_LabelSequence subShapes;
    XCAFDoc_ShapeTool::GetSubShapes(referred, subShapes);
    for (int i = 1; i <= subShapes.Length(); ++i) {
      std::string subName = labelName(subShapes.Value(i));
      TopoDS_Shape sub = XCAFDoc_ShapeTool::GetShape(subShapes.Value(i));
      if (!subName.empty() && !sub.IsNull()) out_.names.push_back({sub.Moved(loc), subName});
    }
  }

  void finish() { out_.shape = compound_; }
  int count() const { return count_; }

 private:
  ReadResult& out_;
  BRep_Builder builder_;
  TopoDS_Compound compound_;
  int count_ = 0;
};

bool hasFaces(const TopoDS_Shape& shape) {
  return !shape.IsNull() && TopExp_Explorer(shape, TopAbs_FACE).More();
}

void collectDocument(const Handle(TDocStd_Document)& doc, ReadResult& out) {
  Handle(XCAFDoc_ShapeTool) shapeTool = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
  TDF_LabelSequence roots;
  shapeTool->GetFreeShapes(roots);
  XcafCollector collector(out);
  for (int i = 1; i <= roots.Length(); ++i) collector.collect(roots.Value(i), {}, {});
  collector.finish();
}

// RAII for an XCAF document so that every path closes it.
class XcafDocument {
 public:
  XcafDocument() {
    // Auto-naming would name every unnamed label "SOLID", "FACE", ...: not the file's names.
    XCAFDoc_ShapeTool::SetAutoNaming(false);
    app_ = XCAFApp_Application::GetApplication();
    app_->NewDocument("MDTV-XCAF", doc_);
  }
  ~XcafDocument() {
    try {
      if (!doc_.IsNull() && doc_->IsOpened()) app_->Close(doc_);
    } catch (const Standard_Failure&) {
    }
  }
  Handle(TDocStd_Document)& doc() { return doc_; }

 private:
  Handle(XCAFApp_Application) app_;
  Handle(TDocStd_Document) doc_;
};

const char* statusText(IFSelect_ReturnStatus status) {
  switch (status) {
    case IFSelect_RetVoid: return "nothing to read";
    case IFSelect_RetError: return "syntax error (corrupt or truncated file?)";
    case IFSelect_RetFail: return "read failed (corrupt or truncated file?)";
    case IFSelect_RetStop: return "read stopped (corrupt or truncated file?)";
    default: return "read error";
  }
}

ReadResult readStep(const std::string& path) {
  ReadResult out;
  {
    STEPCAFControl_Reader reader;
    // Named faces come as sub-shape labels; the parameter exists once the reader's
    // constructor has initialised the controller.
    Interface_Static::SetIVal("read.stepcaf.subshapes.name", 1);
    reader.SetNameMode(true);
    reader.SetColorMode(false);
    reader.SetLayerMode(false);
    reader.SetPropsMode(false);
    reader.SetGDTMode(false);
    reader.SetMatMode(false);
    reader.SetViewMode(false);
    const IFSelect_ReturnStatus status = reader.ReadFile(path.c_str());
    if (status != IFSelect_RetDone) throwInput(path + ": STEP " + statusText(status));
    if (reader.NbRootsForTransfer() == 0) throwInput(path + ": STEP file holds no shape");
    XcafDocument doc;
    bool transferred = false;
    try {
      transferred = reader.Transfer(doc.doc());
    } catch (const Standard_Failure&) {
      transferred = false;  // fall back to the plain reader below
    }
    if (transferred) collectDocument(doc.doc(), out);
    if (hasFaces(out.shape)) return out;
  }
  // Fallback: the plain reader (no names) transfers what XCAF could not.
  out = ReadResult{};
  STEPControl_Reader plain;
  const IFSelect_ReturnStatus status = plain.ReadFile(path.c_str());
  if (status != IFSelect_RetDone) throwInput(path + ": STEP " + statusText(status));
  plain.TransferRoots();
  out.shape = plain.OneShape();
  if (!hasFaces(out.shape)) throwInput(path + ": STEP file holds no surface or solid");
  out.warnings.push_back(path + ": read without XCAF (its product and face names are lost), so name selectors in attribute files match nothing");
  return out;
}

ReadResult readIges(const std::string& path) {
  ReadResult out;
  {
    IGESCAFControl_Reader reader;
    reader.SetNameMode(true);
    reader.SetColorMode(false);
    reader.SetLayerMode(false);
    const IFSelect_ReturnStatus status = reader.ReadFile(path.c_str());
    if (status != IFSelect_RetDone) throwInput(path + ": IGES " + statusText(status));
    XcafDocument doc;
    bool transferred = false;
    try {
      transferred = reader.Transfer(doc.doc());
    } catch (const Standard_Failure&) {
      transferred = false;
    }
    if (transferred) collectDocument(doc.doc(), out);
    if (hasFaces(out.shape)) return out;
  }
  out = ReadResult{};
  IGESControl_Reader plain;
  const IFSelect_ReturnStatus status = plain.ReadFile(path.c_str());
  if (status != IFSelect_RetDone) throwInput(path + ": IGES " + statusText(status));
  plain.TransferRoots();
  out.shape = plain.OneShape();
  if (!hasFaces(out.shape)) throwInput(path + ": IGES file holds no surface or solid");
  out.warnings.push_back(path + ": read without XCAF (its entity names are lost), so name selectors in attribute files match nothing");
  return out;
}

ReadResult readBrep(const std::string& path) {
  ReadResult out;
  BRep_Builder builder;
  // OCCT's BREP reader does not check its stream: on a truncated file it loops for ever on
  // failed reads. A stream that throws on the first failed read stops it there.
  std::ifstream in(path, std::ios::binary);
  in.exceptions(std::ios::failbit | std::ios::badbit);
  try {
    BRepTools::Read(out.shape, in, builder);
  } catch (const std::ios_base::failure&) {
    throwInput(path + ": not a readable BREP file (it ends early or holds a malformed entry)");
  }
  if (out.shape.IsNull()) throwInput(path + ": not a readable BREP file (corrupt or truncated?)");
  if (!hasFaces(out.shape)) throwInput(path + ": BREP file holds no surface or solid");
  return out;
}

}  // namespace

// OCCT's readers report progress ("Total number of loaded entities", "*** ... ***") on
// stdout through the default messenger; galm prints its own progress and turns any OCCT
// failure into an Error, so only OCCT's failures and worse are let through.
void quietenOcctMessages() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (Message_SequenceOfPrinters::Iterator it(Message::DefaultMessenger()->Printers()); it.More();
         it.Next())
      it.Value()->SetTraceLevel(Message_Fail);
  });
}

ReadResult readShapeFile(const std::string& path) {
  quietenOcctMessages();
  const Format format = formatOf(path);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throwInput(path + ": file not found");
  if (!std::filesystem::is_regular_file(path, ec)) throwInput(path + ": not a regular file");
  if (std::filesystem::file_size(path, ec) == 0) throwInput(path + ": empty file");
  if (!std::ifstream(path).good()) throwInput(path + ": cannot open file");
  try {
    switch (format) {
      case Format::Step: return readStep(path);
      case Format::Iges: return readIges(path);
      case Format::Brep: return readBrep(path);
    }
  } catch (const Standard_Failure& failure) {
    rethrowOcc(failure, path, "reading failed");
  }
  throwInput(path + ": unsupported format");
}

}  // namespace galm::model
