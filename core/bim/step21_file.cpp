#include "core/bim/step21_file.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

namespace asbuilt::bim {

// Scans the file once: sections, header instances, and the DATA instances'
// spans. Argument values are not parsed here (see Step21File::Arguments).
class Step21Parser {
 public:
  Step21Parser(Step21File& file) : f_(file), s_(file.text_) {}

  Status Run() {
    if (Status st = ExpectKeyword("ISO-10303-21"); !st.ok()) return st;
    if (Status st = ExpectChar(';'); !st.ok()) return st;
    if (Status st = ExpectKeyword("HEADER"); !st.ok()) return st;
    if (Status st = ExpectChar(';'); !st.ok()) return st;
    if (Status st = ParseHeader(); !st.ok()) return st;
    if (Status st = ExpectKeyword("DATA"); !st.ok()) return st;
    if (Status st = SkipSpace(); !st.ok()) return st;
    if (pos_ < s_.size() && s_[pos_] == '(') {  // edition 3 DATA('name',(schema))
      size_t end = 0;
      if (Status st = SkipBalanced(pos_, end); !st.ok()) return st;
      pos_ = end;
    }
    if (Status st = ExpectChar(';'); !st.ok()) return st;
    if (Status st = ParseData(); !st.ok()) return st;
    if (Status st = ExpectKeyword("END-ISO-10303-21"); !st.ok()) return st;
    return ExpectChar(';');
  }

 private:
  Step21File& f_;
  std::string_view s_;
  size_t pos_ = 0;

  Error Fail(size_t at, const std::string& what) const {
    std::string m = f_.name_;
    m += ": byte ";
    m += std::to_string(at);
    m += " (line ";
    m += std::to_string(f_.LineOf(at));
    m += "): ";
    // Whatever was expected, running into the end of the text means the
    // file was cut off.
    if (pos_ >= s_.size() && what.find("truncated") == std::string::npos) m += "file truncated: ";
    m += what;
    return MakeError(ErrorCode::kInvalidData, std::move(m));
  }

  Status SkipSpace() {
    while (pos_ < s_.size()) {
      const char c = s_[pos_];
      if (c == ' ' || c == '\t' || c == '\r' || c == '\n') {
        ++pos_;
      } else if (c == '/' && pos_ + 1 < s_.size() && s_[pos_ + 1] == '*') {
        const size_t end = s_.find("*/", pos_ + 2);
        if (end == std::string_view::npos) return Fail(pos_, "file truncated in a comment");
        pos_ = end + 2;
      } else {
        break;
      }
    }
    return Status::Ok();
  }

  static bool KeywordChar(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '!';
  }

  std::string_view ReadKeyword() {
    const size_t start = pos_;
    while (pos_ < s_.size() && KeywordChar(s_[pos_])) ++pos_;
    return s_.substr(start, pos_ - start);
  }

  Status ExpectKeyword(std::string_view word) {
    if (Status st = SkipSpace(); !st.ok()) return st;
    if (pos_ >= s_.size()) return Fail(pos_, std::string("file truncated: expected ") + std::string(word));
    const size_t at = pos_;
    const std::string_view got = ReadKeyword();
    if (got != word) {
      std::string m = "expected ";
      m += word;
      m += got.empty() ? std::string(" but found '") + s_[at] + "'" : " but found " + std::string(got);
      return Fail(at, m);
    }
    return Status::Ok();
  }

  Status ExpectChar(char c) {
    if (Status st = SkipSpace(); !st.ok()) return st;
    if (pos_ >= s_.size()) return Fail(pos_, std::string("file truncated: expected '") + c + "'");
    if (s_[pos_] != c) return Fail(pos_, std::string("expected '") + c + "' but found '" + s_[pos_] + "'");
    ++pos_;
    return Status::Ok();
  }

  // From the '(' at `open` to just past its matching ')', skipping strings,
  // binaries and comments.
  Status SkipBalanced(size_t open, size_t& end) const {
    int depth = 0;
    for (size_t i = open; i < s_.size(); ++i) {
      const char c = s_[i];
      if (c == '\'') {
        const size_t string_start = i;
        for (++i;; ++i) {
          if (i >= s_.size()) return Fail(string_start, "file truncated inside a string");
          if (s_[i] == '\'') {
            if (i + 1 < s_.size() && s_[i + 1] == '\'') { ++i; continue; }
            break;
          }
        }
      } else if (c == '"') {
        const size_t close = s_.find('"', i + 1);
        if (close == std::string_view::npos) return Fail(i, "file truncated inside a binary value");
        i = close;
      } else if (c == '/' && i + 1 < s_.size() && s_[i + 1] == '*') {
        const size_t close = s_.find("*/", i + 2);
        if (close == std::string_view::npos) return Fail(i, "unterminated comment");
        i = close + 1;
      } else if (c == '(') {
        ++depth;
      } else if (c == ')') {
        if (--depth == 0) { end = i + 1; return Status::Ok(); }
      } else if (c == ';' ) {
        return Fail(i, "';' inside an unclosed parameter list");
      }
    }
    return Fail(open, "file truncated: unclosed '('");
  }

  Status ParseHeader() {
    while (true) {
      if (Status st = SkipSpace(); !st.ok()) return st;
      const size_t at = pos_;
      const std::string_view word = ReadKeyword();
      if (word == "ENDSEC") break;
      if (word.empty()) {
        if (pos_ >= s_.size()) return Fail(at, "file truncated in HEADER");
        return Fail(at, std::string("unexpected '") + s_[at] + "' in HEADER");
      }
      if (Status st = SkipSpace(); !st.ok()) return st;
      if (pos_ >= s_.size() || s_[pos_] != '(') return Fail(pos_, "expected '(' after " + std::string(word));
      const size_t open = pos_;
      size_t end = 0;
      if (Status st = SkipBalanced(open, end); !st.ok()) return st;
      pos_ = end;
      if (Status st = ExpectChar(';'); !st.ok()) return st;
      if (word == "FILE_SCHEMA") {
        if (Status st = ReadSchemas(open, end); !st.ok()) return st;
      }
    }
    if (Status st = ExpectChar(';'); !st.ok()) return st;
    if (f_.schemas_.empty()) return Fail(pos_, "HEADER has no FILE_SCHEMA");
    return Status::Ok();
  }

  Status ReadSchemas(size_t open, size_t end) {
    Result<std::vector<StepValue>> args = ParseStepArguments(s_.substr(open + 1, end - open - 2), open + 1);
    if (!args.ok()) return Fail(open, "FILE_SCHEMA: " + args.error().message);
    if (args->size() != 1 || (*args)[0].kind != StepValue::Kind::kList)
      return Fail(open, "FILE_SCHEMA is not a list of schema names");
    for (const StepValue& v : (*args)[0].items) {
      if (v.kind != StepValue::Kind::kString) return Fail(open, "FILE_SCHEMA holds a non-string");
      f_.schemas_.push_back(v.text);
    }
    if (f_.schemas_.empty()) return Fail(open, "FILE_SCHEMA is empty");
    return Status::Ok();
  }

  Status ParseData() {
    while (true) {
      if (Status st = SkipSpace(); !st.ok()) return st;
      if (pos_ >= s_.size()) return Fail(pos_, "file truncated in DATA (no ENDSEC)");
      if (s_[pos_] != '#') {
        const size_t at = pos_;
        const std::string_view word = ReadKeyword();
        if (word == "ENDSEC") {
          f_.data_end_ = at;
          return ExpectChar(';');
        }
        return Fail(at, std::string("expected '#' or ENDSEC in DATA but found '") + s_[at] + "'");
      }
      if (Status st = ParseInstance(); !st.ok()) return st;
    }
  }

  Status ParseInstance() {
    StepEntity e;
    e.offset = pos_;
    ++pos_;
    const size_t digits = pos_;
    while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    const auto [p, ec] = std::from_chars(s_.data() + digits, s_.data() + pos_, e.id);
    if (pos_ == digits || ec != std::errc() || e.id <= 0) return Fail(e.offset, "bad instance number");
    if (Status st = ExpectChar('='); !st.ok()) return st;
    if (Status st = SkipSpace(); !st.ok()) return st;
    if (pos_ >= s_.size()) return Fail(e.offset, "file truncated in an instance");
    size_t open = pos_;
    if (s_[pos_] == '(') {
      e.complex = true;
    } else {
      const size_t at = pos_;
      const std::string_view word = ReadKeyword();
      if (word.empty()) return Fail(at, std::string("expected an entity name but found '") + s_[at] + "'");
      e.type.assign(word);
      for (char& c : e.type) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      if (Status st = SkipSpace(); !st.ok()) return st;
      if (pos_ >= s_.size()) return Fail(e.offset, "file truncated in an instance");
      if (s_[pos_] != '(') return Fail(pos_, "expected '(' after " + e.type);
      open = pos_;
    }
    size_t end = 0;
    if (Status st = SkipBalanced(open, end); !st.ok()) return st;
    e.args_offset = e.complex ? open : open + 1;
    e.args_length = e.complex ? end - open : end - open - 2;
    pos_ = end;
    if (Status st = ExpectChar(';'); !st.ok()) return st;
    e.length = pos_ - e.offset;
    if (!f_.index_.emplace(e.id, f_.entities_.size()).second)
      return Fail(e.offset, "duplicate instance #" + std::to_string(e.id));
    f_.max_id_ = std::max(f_.max_id_, e.id);
    f_.entities_.push_back(std::move(e));
    return Status::Ok();
  }
};

Result<Step21File> Step21File::Parse(std::string text, std::string_view name) {
  Step21File file;
  file.name_ = std::string(name);
  file.text_ = std::move(text);
  Step21Parser parser(file);
  if (Status st = parser.Run(); !st.ok()) return st.error();
  return file;
}

Result<Step21File> Step21File::Read(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    return MakeError(ErrorCode::kNotFound, path + ": no such file");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (!in.good() && !in.eof()) return MakeError(ErrorCode::kIoError, path + ": cannot read");
  return Parse(std::move(buffer).str(), path);
}

const StepEntity* Step21File::Find(int64_t id) const {
  const auto it = index_.find(id);
  return it == index_.end() ? nullptr : &entities_[it->second];
}

Result<std::vector<StepValue>> Step21File::Arguments(const StepEntity& e) const {
  if (e.complex)
    return MakeError(ErrorCode::kUnsupportedFormat,
                     name_ + ": #" + std::to_string(e.id) + " is a complex instance (not interpreted)");
  Result<std::vector<StepValue>> values = ParseStepArguments(ArgsText(e), e.args_offset);
  if (!values.ok()) {
    std::string m = name_;
    m += ": #";
    m += std::to_string(e.id);
    m += " (line ";
    m += std::to_string(LineOf(e.offset));
    m += "): ";
    m += values.error().message;
    return MakeError(ErrorCode::kInvalidData, std::move(m));
  }
  return values;
}

std::vector<int64_t> Step21File::IdsOfType(std::string_view type) const {
  std::vector<int64_t> ids;
  for (const StepEntity& e : entities_)
    if (e.type == type) ids.push_back(e.id);
  return ids;
}

size_t Step21File::LineOf(size_t offset) const {
  const size_t end = std::min(offset, text_.size());
  return 1 + static_cast<size_t>(std::count(text_.begin(), text_.begin() + static_cast<std::ptrdiff_t>(end), '\n'));
}

Status Step21Edits::Replace(int64_t id, std::string_view type, std::string_view args) {
  const StepEntity* e = file_.Find(id);
  if (e == nullptr) return MakeError(ErrorCode::kNotFound, file_.name() + ": no instance #" + std::to_string(id));
  if (e->complex)
    return MakeError(ErrorCode::kInvalidArgument, "#" + std::to_string(id) + " is a complex instance");
  if (!replaced_ids_.emplace(id, true).second)
    return MakeError(ErrorCode::kInvalidArgument, "#" + std::to_string(id) + " replaced twice");
  std::string text = "#";
  text += std::to_string(id);
  text += '=';
  text += type;
  text += '(';
  text += args;
  text += ");";
  replacements_[e->offset] = {e->length, std::move(text)};
  return Status::Ok();
}

int64_t Step21Edits::Append(std::string_view type, std::string_view args) {
  const int64_t id = next_id_++;
  appended_ += '#';
  appended_ += std::to_string(id);
  appended_ += '=';
  appended_ += type;
  appended_ += '(';
  appended_ += args;
  appended_ += ");";
  appended_ += newline_;
  return id;
}

std::string Step21Edits::Write() const {
  const std::string& text = file_.text();
  std::string out;
  out.reserve(text.size() + appended_.size() + 1024);
  size_t copied = 0;
  for (const auto& [offset, replacement] : replacements_) {
    out.append(text, copied, offset - copied);
    out += replacement.second;
    copied = offset + replacement.first;
  }
  const size_t data_end = file_.data_end();
  out.append(text, copied, data_end - copied);
  // New instances start on a fresh line, before the DATA section's ENDSEC.
  if (!appended_.empty() && !out.empty() && out.back() != '\n') out += newline_;
  out += appended_;
  out.append(text, data_end, std::string::npos);
  return out;
}

}  // namespace asbuilt::bim
