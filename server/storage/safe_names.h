// Names and ids that come from clients. Nothing a client sends becomes part
// of a file-system path except a server-generated id that passed ValidateId
// or a SHA-256 that passed IsSha256Hex: both are [a-z0-9_] only, so "..",
// separators and odd bytes cannot reach open(2).
//
// Display names (datasets, artifacts) are free Unicode text, stored in the
// database only; ValidateName keeps them printable and unambiguous, and
// SanitizeFileName turns one into a harmless file name for downloads.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "core/common/error.h"

namespace asbuilt::storage {

enum class IdKind { kDataset, kUpload, kJob, kArtifact, kApiToken };

// "ds_", "up_", "job_", "art_", "tok_".
std::string_view IdPrefix(IdKind kind);
// Prefix + 32 lowercase hex digits of a fresh random 128-bit value (OpenSSL RAND_bytes).
std::string NewId(IdKind kind);
// kInvalidArgument naming `field` unless `id` is exactly a well-formed id of `kind`.
Status ValidateId(std::string_view id, IdKind kind, std::string_view field);

inline constexpr size_t kMaxNameBytes = 255;
// A display name: valid UTF-8, 1..kMaxNameBytes bytes, not "." or "..", no '/'
// or '\\', no control characters (C0, DEL, C1), no Unicode line separators or
// bidirectional overrides (which can make "evil.exe" look like "exe.live"),
// no leading or trailing white space. kInvalidArgument naming `field`.
Status ValidateName(std::string_view name, std::string_view field);

inline constexpr size_t kMaxArtifactNameBytes = 128;
// An artifact name (common.proto): 1..128 characters of [A-Za-z0-9._-], not
// starting with '.', so it is also a safe file name on every client.
// kInvalidArgument naming `field`.
Status ValidateArtifactName(std::string_view name, std::string_view field);

// A name safe to create in a client's folder: every character ValidateName
// refuses and <>:"|?* (Windows) becomes '_'; never empty, ".", or "..".
std::string SanitizeFileName(std::string_view name);

// A fresh bearer secret: "abt_" + 64 hex digits (256 random bits).
std::string NewApiTokenSecret();

}  // namespace asbuilt::storage
