// Test-only helpers (header-only, not in the library): JPEG files with EXIF
// built byte by byte, independent of the exiv2 reader under test, and
// tar / tar.gz / zip archives written with libarchive. Tests that include
// this link LibArchive::LibArchive.
#pragma once

#include <archive.h>
#include <archive_entry.h>

#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace asbuilt::image::testing {

using Bytes = std::vector<uint8_t>;

struct ExifSpec {
  std::optional<std::string> make = {};
  std::optional<std::string> model = {};
  std::optional<std::string> date_time_original = {};  // "YYYY:MM:DD HH:MM:SS"
  std::optional<double> focal_length_mm = {};
  std::optional<uint16_t> focal_length_35mm = {};
  std::optional<double> latitude_deg = {};   // signed; refs follow the sign
  std::optional<double> longitude_deg = {};
  std::optional<double> altitude_m = {};     // signed; ref 1 when negative
  std::optional<double> dop = {};
  std::optional<double> horizontal_error_m = {};
};

namespace detail {

struct IfdEntry {
  uint16_t tag;
  uint16_t type;  // 1 BYTE, 2 ASCII, 3 SHORT, 4 LONG, 5 RATIONAL
  uint32_t count;
  Bytes value;    // little endian
};

inline void Put16(Bytes& b, uint32_t v) { b.push_back(v & 0xFF); b.push_back((v >> 8) & 0xFF); }
inline void Put32(Bytes& b, uint32_t v) { Put16(b, v & 0xFFFF); Put16(b, v >> 16); }

inline IfdEntry Ascii(uint16_t tag, const std::string& s) {
  Bytes v(s.begin(), s.end());
  v.push_back(0);
  return {tag, 2, static_cast<uint32_t>(v.size()), v};
}
inline IfdEntry Short(uint16_t tag, uint16_t x) { Bytes v; Put16(v, x); return {tag, 3, 1, v}; }
inline IfdEntry Long(uint16_t tag, uint32_t x) { Bytes v; Put32(v, x); return {tag, 4, 1, v}; }
inline IfdEntry Byte(uint16_t tag, uint8_t x) { return {tag, 1, 1, Bytes{x}}; }
inline IfdEntry Rationals(uint16_t tag, const std::vector<std::pair<uint32_t, uint32_t>>& rs) {
  Bytes v;
  for (const auto& [n, d] : rs) { Put32(v, n); Put32(v, d); }
  return {tag, 5, static_cast<uint32_t>(rs.size()), v};
}
inline std::pair<uint32_t, uint32_t> Rational(double x, uint32_t den = 10000) {
  return {static_cast<uint32_t>(std::llround(x * den)), den};
}
// Degrees as whole degrees, whole minutes and seconds to 1/10000 s.
inline IfdEntry Dms(uint16_t tag, double degrees) {
  const double a = std::abs(degrees);
  const double d = std::floor(a);
  const double m = std::floor((a - d) * 60.0);
  const double s = (a - d - m / 60.0) * 3600.0;
  return Rationals(tag, {{static_cast<uint32_t>(d), 1}, {static_cast<uint32_t>(m), 1}, Rational(s)});
}

// One IFD starting at `offset` in the TIFF stream; values over 4 bytes go
// right after it.
inline Bytes SerializeIfd(std::vector<IfdEntry> entries, uint32_t offset) {
  Bytes out, data;
  const uint32_t data_start = offset + 2 + 12 * static_cast<uint32_t>(entries.size()) + 4;
  Put16(out, static_cast<uint32_t>(entries.size()));
  for (const IfdEntry& e : entries) {
    Put16(out, e.tag);
    Put16(out, e.type);
    Put32(out, e.count);
    if (e.value.size() <= 4) {
      Bytes inline_value = e.value;
      inline_value.resize(4, 0);
      out.insert(out.end(), inline_value.begin(), inline_value.end());
    } else {
      Put32(out, data_start + static_cast<uint32_t>(data.size()));
      data.insert(data.end(), e.value.begin(), e.value.end());
      if (data.size() % 2) data.push_back(0);
    }
  }
  Put32(out, 0);  // no next IFD
  out.insert(out.end(), data.begin(), data.end());
  return out;
}

inline Bytes BuildTiff(const ExifSpec& spec) {
  std::vector<IfdEntry> exif, gps;
  if (spec.date_time_original) exif.push_back(Ascii(0x9003, *spec.date_time_original));
  if (spec.focal_length_mm) exif.push_back(Rationals(0x920A, {Rational(*spec.focal_length_mm, 100)}));
  if (spec.focal_length_35mm) exif.push_back(Short(0xA405, *spec.focal_length_35mm));
  if (spec.latitude_deg && spec.longitude_deg) {
    gps.push_back({0x0000, 1, 4, Bytes{2, 3, 0, 0}});  // GPSVersionID
    gps.push_back(Ascii(0x0001, *spec.latitude_deg < 0 ? "S" : "N"));
    gps.push_back(Dms(0x0002, *spec.latitude_deg));
    gps.push_back(Ascii(0x0003, *spec.longitude_deg < 0 ? "W" : "E"));
    gps.push_back(Dms(0x0004, *spec.longitude_deg));
    if (spec.altitude_m) {
      gps.push_back(Byte(0x0005, *spec.altitude_m < 0 ? 1 : 0));
      gps.push_back(Rationals(0x0006, {Rational(std::abs(*spec.altitude_m), 100)}));
    }
    if (spec.dop) gps.push_back(Rationals(0x000B, {Rational(*spec.dop, 10)}));
    if (spec.horizontal_error_m) gps.push_back(Rationals(0x001F, {Rational(*spec.horizontal_error_m, 100)}));
  }
  auto ifd0 = [&](uint32_t exif_offset, uint32_t gps_offset) {
    std::vector<IfdEntry> e;
    if (spec.make) e.push_back(Ascii(0x010F, *spec.make));
    if (spec.model) e.push_back(Ascii(0x0110, *spec.model));
    e.push_back(Short(0x0112, 1));  // Orientation: keeps IFD0 non-empty
    if (!exif.empty()) e.push_back(Long(0x8769, exif_offset));
    if (!gps.empty()) e.push_back(Long(0x8825, gps_offset));
    return SerializeIfd(e, 8);
  };
  const uint32_t exif_offset = 8 + static_cast<uint32_t>(ifd0(0, 0).size());
  const Bytes exif_ifd = exif.empty() ? Bytes{} : SerializeIfd(exif, exif_offset);
  const uint32_t gps_offset = exif_offset + static_cast<uint32_t>(exif_ifd.size());
  const Bytes gps_ifd = gps.empty() ? Bytes{} : SerializeIfd(gps, gps_offset);
  Bytes tiff = {'I', 'I', 0x2A, 0x00, 8, 0, 0, 0};
  const Bytes first = ifd0(exif_offset, gps_offset);
  tiff.insert(tiff.end(), first.begin(), first.end());
  tiff.insert(tiff.end(), exif_ifd.begin(), exif_ifd.end());
  tiff.insert(tiff.end(), gps_ifd.begin(), gps_ifd.end());
  return tiff;
}

inline void PutBe16(Bytes& b, uint32_t v) { b.push_back((v >> 8) & 0xFF); b.push_back(v & 0xFF); }

}  // namespace detail

// A structurally complete baseline JPEG of width x height (SOI, optional
// APP1 Exif, SOF0, SOS, a few bytes of entropy-coded data with a stuffed
// 0xFF, EOI). Its pixels do not decode (no tables): metadata readers and
// the structure check need none.
inline Bytes MakeJpeg(uint16_t width, uint16_t height, const std::optional<ExifSpec>& exif = std::nullopt) {
  using detail::PutBe16;
  Bytes j = {0xFF, 0xD8};
  if (exif) {
    const Bytes tiff = detail::BuildTiff(*exif);
    j.insert(j.end(), {0xFF, 0xE1});
    PutBe16(j, static_cast<uint32_t>(2 + 6 + tiff.size()));
    j.insert(j.end(), {'E', 'x', 'i', 'f', 0, 0});
    j.insert(j.end(), tiff.begin(), tiff.end());
  }
  j.insert(j.end(), {0xFF, 0xC0, 0x00, 0x11, 0x08});
  PutBe16(j, height);
  PutBe16(j, width);
  j.insert(j.end(), {0x03, 0x01, 0x22, 0x00, 0x02, 0x11, 0x01, 0x03, 0x11, 0x01});
  j.insert(j.end(), {0xFF, 0xDA, 0x00, 0x0C, 0x03, 0x01, 0x00, 0x02, 0x11, 0x03, 0x11, 0x00, 0x3F, 0x00});
  j.insert(j.end(), {0x12, 0x34, 0xFF, 0x00, 0x56, 0x78, 0x9A});
  j.insert(j.end(), {0xFF, 0xD9});
  return j;
}

enum class Container { kTar, kTarGz, kZip };

struct Member {
  std::string name;
  Bytes data;
  enum Kind { kFile, kDir, kSymlink, kHardlink, kCharDevice } kind = kFile;
  std::string link_target;  // symlinks and hard links
};

inline Member File(std::string name, Bytes data) { return {std::move(name), std::move(data), Member::kFile, {}}; }
inline Member File(std::string name, const std::string& text) { return File(std::move(name), Bytes(text.begin(), text.end())); }

// Throws std::runtime_error on a libarchive failure (tests only).
inline void WriteArchive(const std::string& path, Container container, const std::vector<Member>& members) {
  archive* a = archive_write_new();
  const auto check = [&](int rc, const char* what) {
    if (rc < ARCHIVE_WARN) {
      std::string why = archive_error_string(a) != nullptr ? archive_error_string(a) : "?";
      archive_write_free(a);
      throw std::runtime_error(std::string(what) + ": " + why);
    }
  };
  if (container == Container::kZip) {
    check(archive_write_set_format_zip(a), "zip format");
  } else {
    check(archive_write_set_format_pax_restricted(a), "tar format");
    if (container == Container::kTarGz) check(archive_write_add_filter_gzip(a), "gzip");
  }
  check(archive_write_open_filename(a, path.c_str()), "open");
  for (const Member& m : members) {
    archive_entry* e = archive_entry_new();
    archive_entry_set_pathname(e, m.name.c_str());
    archive_entry_set_perm(e, 0644);
    switch (m.kind) {
      case Member::kFile:
        archive_entry_set_filetype(e, AE_IFREG);
        archive_entry_set_size(e, static_cast<la_int64_t>(m.data.size()));
        break;
      case Member::kDir: archive_entry_set_filetype(e, AE_IFDIR); archive_entry_set_perm(e, 0755); break;
      case Member::kSymlink:
        archive_entry_set_filetype(e, AE_IFLNK);
        archive_entry_set_symlink(e, m.link_target.c_str());
        break;
      case Member::kHardlink:
        archive_entry_set_filetype(e, AE_IFREG);
        archive_entry_set_hardlink(e, m.link_target.c_str());
        archive_entry_set_size(e, 0);
        break;
      case Member::kCharDevice:
        archive_entry_set_filetype(e, AE_IFCHR);
        archive_entry_set_rdev(e, 0x0103);
        break;
    }
    const int rc = archive_write_header(a, e);
    archive_entry_free(e);
    check(rc, "header");
    if (m.kind == Member::kFile && !m.data.empty()) {
      if (archive_write_data(a, m.data.data(), m.data.size()) != static_cast<la_ssize_t>(m.data.size())) {
        check(ARCHIVE_FATAL, "data");
      }
    }
  }
  check(archive_write_close(a), "close");
  archive_write_free(a);
}

}  // namespace asbuilt::image::testing
