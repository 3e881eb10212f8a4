// Splitting a text line into fields and parsing numbers, without
// allocations or locale dependence.
#pragma once

#include <string_view>
#include <vector>

namespace asbuilt::io::text {

// A field separator; kBlank means runs of spaces/tabs.
inline constexpr char kBlank = ' ';

// True for empty/blank lines and comments ('#', '//').
bool IsSkippableLine(std::string_view line);
bool IsCommentLine(std::string_view line);
// The comment's text without its marker ("//X,Y,Z" -> "X,Y,Z").
std::string_view CommentBody(std::string_view line);

// ';' if present, else ',', else tab, else kBlank.
char DetectDelimiter(std::string_view line);

// Splits `line` into fields (trimmed of blanks), reusing `fields`. A
// trailing delimiter does not make an empty last field.
void SplitFields(std::string_view line, char delimiter, std::vector<std::string_view>& fields);

// Parses the whole field as a double ("+1.5", "-2e3", "nan", "inf" too).
bool ParseNumber(std::string_view field, double& value);

}  // namespace asbuilt::io::text
