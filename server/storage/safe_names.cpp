#include "server/storage/safe_names.h"

#include <openssl/rand.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>

namespace asbuilt::storage {
namespace {

constexpr size_t kIdRandomBytes = 16;

std::string RandomHex(size_t bytes) {
  unsigned char buffer[64];
  // RAND_bytes only fails when the OS entropy source is broken: ids would then
  // be guessable, so stopping is the safe outcome.
  if (bytes > sizeof(buffer) || RAND_bytes(buffer, static_cast<int>(bytes)) != 1) std::abort();
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  hex.reserve(bytes * 2);
  for (size_t i = 0; i < bytes; ++i) {
    hex.push_back(kHex[buffer[i] >> 4]);
    hex.push_back(kHex[buffer[i] & 0xF]);
  }
  return hex;
}

Status Invalid(std::string_view field, std::string reason) {
  return MakeError(ErrorCode::kInvalidArgument, std::string(field) + ": " + reason);
}

// Decodes one UTF-8 code point at `i` (advancing it); nullopt for malformed,
// overlong or surrogate encodings.
std::optional<uint32_t> DecodeUtf8(std::string_view s, size_t& i) {
  const auto byte = [&](size_t k) { return static_cast<uint8_t>(s[k]); };
  const uint8_t lead = byte(i);
  size_t length = 0;
  uint32_t cp = 0;
  uint32_t min = 0;
  if (lead < 0x80) { ++i; return lead; }
  if ((lead & 0xE0) == 0xC0) { length = 2; cp = lead & 0x1F; min = 0x80; }
  else if ((lead & 0xF0) == 0xE0) { length = 3; cp = lead & 0x0F; min = 0x800; }
  else if ((lead & 0xF8) == 0xF0) { length = 4; cp = lead & 0x07; min = 0x10000; }
  else return std::nullopt;
  if (i + length > s.size()) return std::nullopt;
  for (size_t k = 1; k < length; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80) return std::nullopt;
    cp = (cp << 6) | (byte(i + k) & 0x3F);
  }
  if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return std::nullopt;
  i += length;
  return cp;
}

// Code points a display name must not contain.
bool IsForbiddenCodePoint(uint32_t cp) {
  if (cp < 0x20 || cp == 0x7F) return true;             // C0 controls, DEL
  if (cp >= 0x80 && cp <= 0x9F) return true;            // C1 controls
  if (cp == '/' || cp == '\\') return true;             // path separators
  if (cp == 0x2028 || cp == 0x2029) return true;        // line / paragraph separators
  if (cp >= 0x202A && cp <= 0x202E) return true;        // bidi embeddings and overrides
  if (cp >= 0x2066 && cp <= 0x2069) return true;        // bidi isolates
  if (cp == 0xFEFF) return true;                        // byte-order mark / zero-width no-break
  return false;
}

bool IsWindowsReserved(uint32_t cp) {
  switch (cp) {
    case '<': case '>': case ':': case '"': case '|': case '?': case '*': return true;
    default: return false;
  }
}

}  // namespace

std::string_view IdPrefix(IdKind kind) {
  switch (kind) {
    case IdKind::kDataset: return "ds_";
    case IdKind::kUpload: return "up_";
    case IdKind::kJob: return "job_";
    case IdKind::kArtifact: return "art_";
    case IdKind::kApiToken: return "tok_";
  }
  return "x_";
}

std::string NewId(IdKind kind) {
  return std::string(IdPrefix(kind)) + RandomHex(kIdRandomBytes);
}

Status ValidateId(std::string_view id, IdKind kind, std::string_view field) {
  const std::string_view prefix = IdPrefix(kind);
  if (id.empty()) return Invalid(field, "missing id");
  if (id.size() != prefix.size() + 2 * kIdRandomBytes || id.substr(0, prefix.size()) != prefix) {
    // Do not echo arbitrary client bytes back; the length is enough to debug.
    return Invalid(field, "not a " + std::string(prefix) + " id (expected " + std::string(prefix) + " and " +
                              std::to_string(2 * kIdRandomBytes) + " hex digits, got " +
                              std::to_string(id.size()) + " bytes)");
  }
  for (char c : id.substr(prefix.size())) {
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) {
      return Invalid(field, "not a " + std::string(prefix) + " id (only lowercase hex digits follow the prefix)");
    }
  }
  return Status::Ok();
}

Status ValidateName(std::string_view name, std::string_view field) {
  if (name.empty()) return Invalid(field, "empty name");
  if (name.size() > kMaxNameBytes) {
    return Invalid(field, "name is " + std::to_string(name.size()) + " bytes, the limit is " +
                              std::to_string(kMaxNameBytes));
  }
  if (name == "." || name == "..") return Invalid(field, "\".\" and \"..\" are not names");
  if (name.front() == ' ' || name.back() == ' ') return Invalid(field, "leading or trailing space");
  size_t i = 0;
  while (i < name.size()) {
    const size_t at = i;
    const auto cp = DecodeUtf8(name, i);
    if (!cp) return Invalid(field, "invalid UTF-8 at byte " + std::to_string(at));
    if (IsForbiddenCodePoint(*cp)) {
      return Invalid(field, "forbidden character U+" + [&] {
        char hex[16];
        std::snprintf(hex, sizeof(hex), "%04X", static_cast<unsigned>(*cp));
        return std::string(hex);
      }() + " at byte " + std::to_string(at) + " (no path separators or control characters)");
    }
  }
  return Status::Ok();
}

Status ValidateArtifactName(std::string_view name, std::string_view field) {
  if (name.empty()) return Invalid(field, "empty artifact name");
  if (name.size() > kMaxArtifactNameBytes) {
    return Invalid(field, "artifact name is " + std::to_string(name.size()) + " bytes, the limit is " +
                              std::to_string(kMaxArtifactNameBytes));
  }
  if (name.front() == '.') return Invalid(field, "an artifact name may not start with '.'");
  for (size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                    c == '_' || c == '-';
    if (!ok) return Invalid(field, "character " + std::to_string(static_cast<unsigned char>(c)) + " at byte " +
                                       std::to_string(i) + " is not one of [A-Za-z0-9._-]");
  }
  return Status::Ok();
}

std::string SanitizeFileName(std::string_view name) {
  std::string out;
  size_t i = 0;
  while (i < name.size() && out.size() < kMaxNameBytes - 4) {
    const size_t at = i;
    const auto cp = DecodeUtf8(name, i);
    if (!cp) {
      out.push_back('_');
      i = at + 1;
      continue;
    }
    if (IsForbiddenCodePoint(*cp) || IsWindowsReserved(*cp)) {
      out.push_back('_');
    } else {
      out.append(name.substr(at, i - at));
    }
  }
  while (!out.empty() && (out.back() == ' ' || out.back() == '.')) out.pop_back();
  while (!out.empty() && out.front() == ' ') out.erase(out.begin());
  if (out.empty() || out == "." || out == "..") out.assign(1, '_');
  if (out.front() == '.') out.insert(out.begin(), '_');  // no hidden files from a download
  return out;
}

std::string NewApiTokenSecret() { return "abt_" + RandomHex(32); }

}  // namespace asbuilt::storage
