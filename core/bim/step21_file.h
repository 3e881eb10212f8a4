// A lossless ISO 10303-21 (STEP physical file, "IFC-SPF") layer: the file
// text is kept whole and each DATA instance is indexed by its #id, upper-case
// type and exact byte span. Nothing is interpreted on parse beyond that, so
// every entity a reader does not understand (IFC2X3-only classes, vendor
// entities, complex instances) survives a write unchanged: writing with no
// edits reproduces the input byte for byte.
//
// Why not IFC++ (Debian's libifcplusplus): it maps IFC2X3 into IFC4 classes
// and drops IFC2X3-only entities, so a file written back through it loses
// data (see docs/bim-ifc.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/bim/step21_values.h"
#include "core/common/error.h"

namespace asbuilt::bim {

struct StepEntity {
  int64_t id = 0;
  std::string type;     // upper case ("IFCPIPESEGMENT"); empty for a complex instance
  size_t offset = 0;    // byte offset of the '#' that starts the instance
  size_t length = 0;    // up to and including the closing ';'
  size_t args_offset = 0;  // simple: inside the outer parentheses; complex: the "(A()B())" text
  size_t args_length = 0;
  bool complex = false;    // #1=(A(...)B(...)); kept raw, never interpreted
};

class Step21File {
 public:
  // Parses a whole file. `name` only labels errors. Errors (kInvalidData,
  // naming the byte offset and line): no ISO-10303-21 magic, a missing
  // HEADER / FILE_SCHEMA / DATA / ENDSEC / END-ISO-10303-21, a truncated
  // instance or string, bad syntax, a duplicate #id.
  static Result<Step21File> Parse(std::string text, std::string_view name = "<memory>");
  // Reads `path` (kNotFound / kIoError when it cannot be read) and parses it.
  static Result<Step21File> Read(const std::string& path);

  const std::string& name() const { return name_; }
  const std::string& text() const { return text_; }
  // FILE_SCHEMA names as written ("IFC2X3", "IFC4"), in order.
  const std::vector<std::string>& schemas() const { return schemas_; }
  std::span<const StepEntity> entities() const { return entities_; }
  const StepEntity* Find(int64_t id) const;
  int64_t max_id() const { return max_id_; }
  // Byte offset of the ENDSEC that closes the DATA section (new instances go
  // before it).
  size_t data_end() const { return data_end_; }

  std::string_view Raw(const StepEntity& e) const { return std::string_view(text_).substr(e.offset, e.length); }
  std::string_view ArgsText(const StepEntity& e) const {
    return std::string_view(text_).substr(e.args_offset, e.args_length);
  }
  // The instance's arguments, parsed now. Errors name the file, #id and offset.
  Result<std::vector<StepValue>> Arguments(const StepEntity& e) const;
  // Ids of all simple instances of `type` (upper case), in file order.
  std::vector<int64_t> IdsOfType(std::string_view type) const;

  // "1-based line of `offset`" for messages.
  size_t LineOf(size_t offset) const;

 private:
  std::string name_;
  std::string text_;
  std::vector<std::string> schemas_;
  std::vector<StepEntity> entities_;
  std::unordered_map<int64_t, size_t> index_;
  int64_t max_id_ = 0;
  size_t data_end_ = 0;

  friend class Step21Parser;
};

// Edits to a parsed file: whole-instance replacements keeping the #id, and
// new instances appended before the DATA section's ENDSEC.
class Step21Edits {
 public:
  explicit Step21Edits(const Step21File& file)
      : file_(file), next_id_(file.max_id() + 1),
        newline_(file.text().find("\r\n") != std::string::npos ? "\r\n" : "\n") {}
  // Rewrites instance #id as `#id=TYPE(args);` (args without the outer
  // parentheses). kNotFound when the file has no #id; kInvalidArgument for a
  // complex instance or a second replacement of the same id.
  Status Replace(int64_t id, std::string_view type, std::string_view args);
  // A new instance `#n=TYPE(args);` with n above every id in the file; returns n.
  int64_t Append(std::string_view type, std::string_view args);
  int64_t next_id() const { return next_id_; }

  // The edited file: untouched bytes copied as they are.
  std::string Write() const;

 private:
  const Step21File& file_;
  std::map<size_t, std::pair<size_t, std::string>> replacements_;  // offset -> (old length, new text)
  std::map<int64_t, bool> replaced_ids_;
  std::string appended_;
  int64_t next_id_ = 1;
  std::string newline_;  // the file's own line ending for appended instances
};

}  // namespace asbuilt::bim
