#include "server/inspect/design_model_inspector.h"

#include <nlohmann/json.hpp>

#include <fstream>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "asbuilt/v1/datasets.pb.h"
#include "core/common/ascii_text.h"
#include "server/inspect/content_sniffer.h"
#include "server/inspect/step_scanner.h"
#include "server/inspect/step_values.h"
#include "server/inspect/utf8_text.h"

namespace asbuilt::inspect {

namespace {

constexpr std::string_view kExpected = "a design model (IFC/STEP-21 or a JSON of nominal dimensions)";

enum class TypeClass { kPipeSegment, kDuctSegment, kPipeFitting };

// What the scan collects. Flow segments/fittings are only known to be pipes
// once the IfcRelDefinesByType relations (anywhere in the file, before or
// after them) are resolved, so ids are kept until the end.
struct IfcCounts {
  enum class Section { kStart, kHeader, kBetween, kData, kEnd };
  Section section = Section::kStart;
  std::string schema;
  std::string originating_system, preprocessor;
  bool saw_schema = false, saw_data = false;
  uint64_t entities = 0;
  uint32_t pipe_segments = 0, duct_segments = 0, pipe_fittings = 0;
  std::unordered_set<uint64_t> flow_segments, flow_fittings;
  std::unordered_map<uint64_t, TypeClass> types;
  std::vector<std::pair<uint64_t, std::vector<uint64_t>>> typed_by;  // type id -> objects
};

Error AtByte(const std::filesystem::path& file, uint64_t at, std::string_view reason) {
  return MakeError(ErrorCode::kInvalidData,
                   file.string() + ": byte " + std::to_string(at) + ": " + std::string(reason));
}

std::string FirstString(std::string_view parameter) {
  std::string_view p = TrimAsciiSpace(parameter);
  if (!p.empty() && p.front() == '(') {  // a list: its first element
    p.remove_prefix(1);
    if (!p.empty() && p.back() == ')') p.remove_suffix(1);
    const auto items = SplitParameters(p);
    if (items.empty()) return {};
    p = items.front();
  }
  return DecodeStepString(p).value_or("");
}

Status OnHeaderEntry(const StepStatement& s, IfcCounts& c, const std::filesystem::path& file) {
  const auto call = SplitCall(s.text);
  if (!call) return Status::Ok();  // header entries of other kinds are allowed and ignored
  const auto params = SplitParameters(call->arguments);
  if (call->keyword == "FILE_SCHEMA") {
    c.saw_schema = true;
    c.schema = FirstString(params.empty() ? std::string_view() : params[0]);
    if (c.schema.empty()) return AtByte(file, s.offset, "FILE_SCHEMA names no schema");
  } else if (call->keyword == "FILE_NAME" && params.size() >= 6) {
    c.preprocessor = DecodeStepString(params[4]).value_or("");
    c.originating_system = DecodeStepString(params[5]).value_or("");
  }
  return Status::Ok();
}

void OnInstance(const StepInstance& e, const StepStatement& s, IfcCounts& c) {
  ++c.entities;
  const std::string& k = e.keyword;
  if (k == "IFCPIPESEGMENT") ++c.pipe_segments;
  else if (k == "IFCDUCTSEGMENT") ++c.duct_segments;
  else if (k == "IFCPIPEFITTING") ++c.pipe_fittings;
  else if (k == "IFCFLOWSEGMENT") c.flow_segments.insert(e.id);
  else if (k == "IFCFLOWFITTING") c.flow_fittings.insert(e.id);
  else if (k == "IFCPIPESEGMENTTYPE") c.types.emplace(e.id, TypeClass::kPipeSegment);
  else if (k == "IFCDUCTSEGMENTTYPE") c.types.emplace(e.id, TypeClass::kDuctSegment);
  else if (k == "IFCPIPEFITTINGTYPE") c.types.emplace(e.id, TypeClass::kPipeFitting);
  else if (k == "IFCRELDEFINESBYTYPE" && s.complete) {
    // (GlobalId, OwnerHistory, Name, Description, RelatedObjects, RelatingType)
    const auto params = SplitParameters(e.arguments);
    if (params.size() >= 6) {
      if (const auto type = ParseReference(params[5])) c.typed_by.emplace_back(*type, ParseReferenceList(params[4]));
    }
  }
}

std::string_view StripBom(std::string_view text) {
  return text.substr(0, 3) == "\xEF\xBB\xBF" ? TrimAsciiSpace(text.substr(3)) : text;
}

bool IsKeywordStatement(std::string_view text, std::string_view keyword) {
  text = TrimAsciiSpace(text);
  if (text.substr(0, keyword.size()) != keyword) return false;
  const std::string_view rest = TrimAsciiSpace(text.substr(keyword.size()));
  return rest.empty() || rest.front() == '(';  // "DATA" or "DATA('name', ...)" (edition 3)
}

Status OnStatement(const StepStatement& s, IfcCounts& c, const std::filesystem::path& file) {
  using Section = IfcCounts::Section;
  switch (c.section) {
    case Section::kStart:
      if (StripBom(s.text) != "ISO-10303-21") return AtByte(file, s.offset, "not an ISO-10303-21 file");
      c.section = Section::kBetween;
      return Status::Ok();
    case Section::kHeader:
      if (IsKeywordStatement(s.text, "ENDSEC")) {
        c.section = Section::kBetween;
        return Status::Ok();
      }
      return OnHeaderEntry(s, c, file);
    case Section::kData:
      if (IsKeywordStatement(s.text, "ENDSEC")) {
        c.section = Section::kBetween;
        return Status::Ok();
      }
      if (const auto e = ParseInstance(s.text)) {
        OnInstance(*e, s, c);
        return Status::Ok();
      }
      return AtByte(file, s.offset, "expected an entity instance '#n=...' in the DATA section");
    case Section::kBetween:
      if (IsKeywordStatement(s.text, "HEADER")) c.section = Section::kHeader;
      else if (IsKeywordStatement(s.text, "DATA")) {
        c.section = Section::kData;
        c.saw_data = true;
      } else if (IsKeywordStatement(s.text, "END-ISO-10303-21")) c.section = Section::kEnd;
      else return AtByte(file, s.offset, "expected HEADER, DATA or END-ISO-10303-21");
      return Status::Ok();
    case Section::kEnd:
      break;
  }
  return AtByte(file, s.offset, "statement after END-ISO-10303-21");
}

// Flow segments/fittings whose type says pipe (or duct), each counted once.
void ResolveTypes(IfcCounts& c) {
  std::unordered_set<uint64_t> pipes, ducts, fittings;
  for (const auto& [type, objects] : c.typed_by) {
    const auto t = c.types.find(type);
    if (t == c.types.end()) continue;
    for (const uint64_t object : objects) {
      if (t->second == TypeClass::kPipeSegment && c.flow_segments.count(object)) pipes.insert(object);
      if (t->second == TypeClass::kDuctSegment && c.flow_segments.count(object)) ducts.insert(object);
      if (t->second == TypeClass::kPipeFitting && c.flow_fittings.count(object)) fittings.insert(object);
    }
  }
  c.pipe_segments += static_cast<uint32_t>(pipes.size());
  c.duct_segments += static_cast<uint32_t>(ducts.size());
  c.pipe_fittings += static_cast<uint32_t>(fittings.size());
}

Result<v1::DatasetMetadata> InspectIfc(const std::filesystem::path& file, const Progress& progress) {
  IfcCounts c;
  StepCallbacks callbacks;
  callbacks.want_full = [&](std::string_view head) {
    if (c.section == IfcCounts::Section::kHeader) return true;
    const auto e = ParseInstance(head);
    return e && e->keyword == "IFCRELDEFINESBYTYPE";
  };
  callbacks.on_statement = [&](const StepStatement& s) { return OnStatement(s, c, file); };
  if (Status s = ScanStepFile(file, callbacks, progress); !s.ok()) return s.error();
  if (c.section != IfcCounts::Section::kEnd) {
    return MakeError(ErrorCode::kInvalidData,
                     file.string() + ": truncated: the file ends before END-ISO-10303-21");
  }
  if (!c.saw_schema) return MakeError(ErrorCode::kInvalidData, file.string() + ": no FILE_SCHEMA in the header");
  if (c.schema.rfind("IFC", 0) != 0) {
    return MakeError(ErrorCode::kInvalidData, file.string() + ": a STEP-21 file of schema '" +
                                                  SanitizeUtf8(c.schema) + "', not an IFC model");
  }
  if (!c.saw_data) return MakeError(ErrorCode::kInvalidData, file.string() + ": no DATA section");
  ResolveTypes(c);
  v1::DatasetMetadata metadata;
  metadata.set_format("ifc");
  v1::DesignModelMetadata* m = metadata.mutable_design_model();
  m->set_schema(SanitizeUtf8(c.schema));
  m->set_entity_count(c.entities);
  m->set_pipe_segment_count(c.pipe_segments);
  m->set_duct_segment_count(c.duct_segments);
  m->set_fitting_count(c.pipe_fittings);
  m->set_authoring_application(SanitizeUtf8(c.originating_system.empty() ? c.preprocessor : c.originating_system));
  return metadata;
}

Result<v1::DatasetMetadata> InspectDimensionsJson(const std::filesystem::path& file) {
  std::error_code ec;
  const uint64_t size = std::filesystem::file_size(file, ec);
  if (ec) return MakeError(ErrorCode::kIoError, file.string() + ": " + ec.message());
  if (size > kMaxDimensionsJsonBytes) {
    return MakeError(ErrorCode::kResourceExhausted,
                     file.string() + ": " + std::to_string(size) + " bytes, more than a JSON of dimensions may have");
  }
  std::ifstream in(file, std::ios::binary);
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    return AtByte(file, e.byte, "not valid JSON");
  }
  if (!doc.is_object()) {
    return MakeError(ErrorCode::kInvalidData,
                     file.string() + ": a JSON of nominal dimensions must be an object, not an " +
                         std::string(doc.is_array() ? "array" : "scalar"));
  }
  v1::DatasetMetadata metadata;
  metadata.set_format("json");
  metadata.mutable_design_model()->set_schema("dimensions-json");
  return metadata;
}

}  // namespace

Result<v1::DatasetMetadata> InspectDesignModel(const std::filesystem::path& file, const Progress& progress) {
  auto content = SniffContent(file);
  if (!content.ok()) return content.error();
  if (*content == ContentKind::kEmpty) {
    return MakeError(ErrorCode::kInvalidData, file.string() + ": byte 0: file is empty");
  }
  if (*content == ContentKind::kStep) return InspectIfc(file, progress);
  if (*content == ContentKind::kJson) return InspectDimensionsJson(file);
  return WrongKindError(file, *content, kExpected);
}

}  // namespace asbuilt::inspect
