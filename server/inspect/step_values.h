// Values inside ISO 10303-21 statements: entity instances ("#12=IFCWALL(...)"),
// parameter lists, references and strings with their escapes decoded to
// UTF-8 (ISO 10303-21 section 6.4.3: '' quote, \\ backslash, \S\ high
// half of ISO 8859-1, \X\hh one ISO 8859-1 byte, \X2\ UCS-2 and \X4\ UCS-4
// runs ended by \X0\; \P?\ code-page switches are dropped).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace asbuilt::inspect {

// "FILE_NAME('a', 'b')" -> keyword "FILE_NAME", arguments "'a', 'b'".
struct StepCall {
  std::string_view keyword;
  std::string_view arguments;  // inside the outer parentheses; may be cut off in a head
};
std::optional<StepCall> SplitCall(std::string_view text);

// "#12 = IFCWALL(...)" -> 12, "IFCWALL" (upper case), the arguments; a
// complex instance "#5=(A()B())" has an empty keyword. nullopt when the
// text is not an instance.
struct StepInstance {
  uint64_t id = 0;
  std::string keyword;
  std::string_view arguments;
};
std::optional<StepInstance> ParseInstance(std::string_view text);

// Top-level comma-separated parameters, each trimmed ("'a,b', (1,2), $" ->
// 3 parameters).
std::vector<std::string_view> SplitParameters(std::string_view arguments);

// "'text'" -> the decoded text; nullopt for anything that is not a string.
std::optional<std::string> DecodeStepString(std::string_view token);

// "#12" -> 12.
std::optional<uint64_t> ParseReference(std::string_view token);
// "(#1, #2)" -> {1, 2}; non-references are skipped.
std::vector<uint64_t> ParseReferenceList(std::string_view token);

}  // namespace asbuilt::inspect
