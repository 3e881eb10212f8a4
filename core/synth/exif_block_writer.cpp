#include "core/synth/exif_block_writer.h"

#include <cmath>
#include <cstdio>
#include <string_view>

namespace asbuilt::synth {

namespace {

// TIFF field types (TIFF 6.0 section 2).
enum class TiffType : uint16_t { kByte = 1, kAscii = 2, kShort = 3, kLong = 4, kRational = 5, kUndefined = 7 };

constexpr uint32_t kSecondsDenominator = 10'000'000;  // 1e-7 arcsecond
constexpr uint32_t kAltitudeDenominator = 10'000;     // 0.1 mm
constexpr uint32_t kMillis = 1000;
constexpr size_t kMaxApp1Payload = 65533;  // segment length field (65535) minus its own 2 bytes

struct Entry {
  uint16_t tag;
  TiffType type;
  uint32_t count;
  std::vector<uint8_t> value;  // little-endian bytes, count * size of type
};

void Put16(std::vector<uint8_t>& out, uint16_t v) {
  out.push_back(static_cast<uint8_t>(v));
  out.push_back(static_cast<uint8_t>(v >> 8));
}
void Put32(std::vector<uint8_t>& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
}

Entry Ascii(uint16_t tag, std::string_view text) {
  std::vector<uint8_t> bytes(text.begin(), text.end());
  bytes.push_back(0);
  return {tag, TiffType::kAscii, static_cast<uint32_t>(bytes.size()), std::move(bytes)};
}
Entry Short(uint16_t tag, uint16_t v) {
  std::vector<uint8_t> bytes;
  Put16(bytes, v);
  return {tag, TiffType::kShort, 1, std::move(bytes)};
}
Entry Long(uint16_t tag, uint32_t v) {
  std::vector<uint8_t> bytes;
  Put32(bytes, v);
  return {tag, TiffType::kLong, 1, std::move(bytes)};
}
Entry Rationals(uint16_t tag, std::initializer_list<std::array<uint32_t, 2>> values) {
  std::vector<uint8_t> bytes;
  for (const auto& r : values) {
    Put32(bytes, r[0]);
    Put32(bytes, r[1]);
  }
  return {tag, TiffType::kRational, static_cast<uint32_t>(values.size()), std::move(bytes)};
}
Entry Bytes(uint16_t tag, TiffType type, std::vector<uint8_t> bytes) {
  const auto count = static_cast<uint32_t>(bytes.size());
  return {tag, type, count, std::move(bytes)};
}

std::array<uint32_t, 2> Fixed(double v, uint32_t denominator) {
  return {static_cast<uint32_t>(std::llround(v * denominator)), denominator};
}

// Bytes an IFD takes: count, entries, next pointer, then its out-of-line values (word aligned).
size_t IfdSize(const std::vector<Entry>& entries) {
  size_t size = 2 + 12 * entries.size() + 4;
  for (const Entry& e : entries) {
    if (e.value.size() > 4) size += e.value.size() + (e.value.size() & 1);
  }
  return size;
}

// Appends the IFD that starts at TIFF offset out.size() (tags ascending, as TIFF requires).
void WriteIfd(std::vector<uint8_t>& out, const std::vector<Entry>& entries) {
  const size_t start = out.size();
  size_t data = start + 2 + 12 * entries.size() + 4;
  Put16(out, static_cast<uint16_t>(entries.size()));
  for (const Entry& e : entries) {
    Put16(out, e.tag);
    Put16(out, static_cast<uint16_t>(e.type));
    Put32(out, e.count);
    if (e.value.size() <= 4) {
      for (size_t i = 0; i < 4; ++i) out.push_back(i < e.value.size() ? e.value[i] : 0);
    } else {
      Put32(out, static_cast<uint32_t>(data));
      data += e.value.size() + (e.value.size() & 1);
    }
  }
  Put32(out, 0);  // no next IFD
  for (const Entry& e : entries) {
    if (e.value.size() <= 4) continue;
    out.insert(out.end(), e.value.begin(), e.value.end());
    if (e.value.size() & 1) out.push_back(0);
  }
}

bool IsPrintableAscii(std::string_view text) {
  for (const char c : text) {
    if (c < 0x20 || c > 0x7e) return false;
  }
  return true;
}

bool IsExifDateTime(std::string_view t) {
  if (t.size() != 19) return false;
  for (size_t i = 0; i < t.size(); ++i) {
    const bool separator = i == 4 || i == 7 || i == 10 || i == 13 || i == 16;
    if (separator ? t[i] != (i == 10 ? ' ' : ':') : (t[i] < '0' || t[i] > '9')) return false;
  }
  return true;
}

Status Validate(const ExifTags& tags) {
  auto bad = [](const std::string& what) { return MakeError(ErrorCode::kInvalidArgument, "exif: " + what); };
  if (!IsPrintableAscii(tags.make) || !IsPrintableAscii(tags.model)) return bad("make and model must be printable ASCII");
  if (!IsExifDateTime(tags.date_time)) return bad("date_time '" + tags.date_time + "' is not YYYY:MM:DD HH:MM:SS");
  if (!(tags.focal_length_mm > 0.0) || tags.focal_length_mm > 4e6) return bad("focal_length_mm must be in (0, 4e6]");
  if (tags.focal_length_35mm < 0 || tags.focal_length_35mm > 65535) return bad("focal_length_35mm must fit 16 bits");
  if (!(tags.focal_plane_px_per_cm > 0.0) || tags.focal_plane_px_per_cm > 4e6) {
    return bad("focal_plane_px_per_cm must be in (0, 4e6]");
  }
  if (tags.width == 0 || tags.height == 0) return bad("width and height must be positive");
  if (tags.gps) {
    const ExifGps& g = *tags.gps;
    if (!(std::abs(g.latitude_deg) <= 90.0)) return bad("latitude must be in [-90, 90]");
    if (!(std::abs(g.longitude_deg) <= 180.0)) return bad("longitude must be in [-180, 180]");
    if (!(std::abs(g.altitude_m) < 4e5)) return bad("altitude must be within 400 km");
  }
  return Status::Ok();
}

std::vector<Entry> ExifIfd(const ExifTags& tags) {
  std::vector<Entry> e;
  e.push_back(Bytes(0x9000, TiffType::kUndefined, {'0', '2', '3', '0'}));  // ExifVersion
  e.push_back(Ascii(0x9003, tags.date_time));                               // DateTimeOriginal
  e.push_back(Ascii(0x9004, tags.date_time));                               // DateTimeDigitized
  e.push_back(Rationals(0x920a, {Fixed(tags.focal_length_mm, kMillis)}));   // FocalLength
  e.push_back(Short(0xa001, 1));                                            // ColorSpace sRGB
  e.push_back(Long(0xa002, tags.width));                                    // PixelXDimension
  e.push_back(Long(0xa003, tags.height));                                   // PixelYDimension
  e.push_back(Rationals(0xa20e, {Fixed(tags.focal_plane_px_per_cm, kMillis)}));  // FocalPlaneXResolution
  e.push_back(Rationals(0xa20f, {Fixed(tags.focal_plane_px_per_cm, kMillis)}));  // FocalPlaneYResolution
  e.push_back(Short(0xa210, 3));                                                 // unit: centimetre
  if (tags.focal_length_35mm > 0) {
    e.push_back(Short(0xa405, static_cast<uint16_t>(tags.focal_length_35mm)));  // FocalLengthIn35mmFilm
  }
  return e;
}

std::vector<Entry> GpsIfd(const ExifGps& g) {
  const auto lat = DegreesToDmsRationals(g.latitude_deg);
  const auto lon = DegreesToDmsRationals(g.longitude_deg);
  std::vector<Entry> e;
  e.push_back(Bytes(0x0000, TiffType::kByte, {2, 3, 0, 0}));  // GPSVersionID
  e.push_back(Ascii(0x0001, g.latitude_deg < 0.0 ? "S" : "N"));
  e.push_back(Rationals(0x0002, {lat[0], lat[1], lat[2]}));
  e.push_back(Ascii(0x0003, g.longitude_deg < 0.0 ? "W" : "E"));
  e.push_back(Rationals(0x0004, {lon[0], lon[1], lon[2]}));
  e.push_back(Bytes(0x0005, TiffType::kByte, {static_cast<uint8_t>(g.altitude_m < 0.0 ? 1 : 0)}));  // GPSAltitudeRef
  e.push_back(Rationals(0x0006, {Fixed(std::abs(g.altitude_m), kAltitudeDenominator)}));
  e.push_back(Ascii(0x0012, "WGS-84"));  // GPSMapDatum
  return e;
}

}  // namespace

std::array<std::array<uint32_t, 2>, 3> DegreesToDmsRationals(double degrees) {
  const double a = std::abs(degrees);
  auto d = static_cast<uint32_t>(std::floor(a));
  const double minutes = (a - d) * 60.0;
  auto m = static_cast<uint32_t>(std::floor(minutes));
  auto s = static_cast<uint64_t>(std::llround((minutes - m) * 60.0 * kSecondsDenominator));
  if (s >= uint64_t{60} * kSecondsDenominator) {  // rounding reached the next minute
    s -= uint64_t{60} * kSecondsDenominator;
    if (++m == 60) {
      m = 0;
      ++d;
    }
  }
  return {{{d, 1}, {m, 1}, {static_cast<uint32_t>(s), kSecondsDenominator}}};
}

Result<std::vector<uint8_t>> BuildExifApp1(const ExifTags& tags) {
  if (Status s = Validate(tags); !s.ok()) return s.error();
  const std::vector<Entry> exif = ExifIfd(tags);
  const std::vector<Entry> gps = tags.gps ? GpsIfd(*tags.gps) : std::vector<Entry>{};
  // IFD0 holds the pointers to the Exif and GPS IFDs, which follow it.
  std::vector<Entry> ifd0;
  ifd0.push_back(Ascii(0x010f, tags.make));
  ifd0.push_back(Ascii(0x0110, tags.model));
  ifd0.push_back(Short(0x0112, 1));  // Orientation: top-left
  ifd0.push_back(Rationals(0x011a, {{{72, 1}}}));
  ifd0.push_back(Rationals(0x011b, {{{72, 1}}}));
  ifd0.push_back(Short(0x0128, 2));  // ResolutionUnit: inch
  ifd0.push_back(Ascii(0x0132, tags.date_time));
  ifd0.push_back(Long(0x8769, 0));
  if (tags.gps) ifd0.push_back(Long(0x8825, 0));
  const size_t exif_offset = 8 + IfdSize(ifd0);
  const size_t gps_offset = exif_offset + IfdSize(exif);
  for (Entry& e : ifd0) {
    if (e.tag == 0x8769) e = Long(0x8769, static_cast<uint32_t>(exif_offset));
    if (e.tag == 0x8825) e = Long(0x8825, static_cast<uint32_t>(gps_offset));
  }

  std::vector<uint8_t> out = {'E', 'x', 'i', 'f', 0, 0};
  std::vector<uint8_t> tiff = {'I', 'I', 42, 0};
  Put32(tiff, 8);
  WriteIfd(tiff, ifd0);
  WriteIfd(tiff, exif);
  if (tags.gps) WriteIfd(tiff, gps);
  out.insert(out.end(), tiff.begin(), tiff.end());
  if (out.size() > kMaxApp1Payload) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "exif: block of " + std::to_string(out.size()) + " bytes exceeds an APP1 segment");
  }
  return out;
}

std::vector<uint8_t> BuildDjiXmpApp1(const DjiXmp& x) {
  char attributes[768];
  std::snprintf(attributes, sizeof(attributes),
                "   drone-dji:AbsoluteAltitude=\"%+.4f\"\n"
                "   drone-dji:RelativeAltitude=\"%+.4f\"\n"
                "   drone-dji:GimbalRollDegree=\"%+.4f\"\n"
                "   drone-dji:GimbalYawDegree=\"%+.4f\"\n"
                "   drone-dji:GimbalPitchDegree=\"%+.4f\"\n"
                "   drone-dji:FlightRollDegree=\"%+.4f\"\n"
                "   drone-dji:FlightYawDegree=\"%+.4f\"\n"
                "   drone-dji:FlightPitchDegree=\"%+.4f\"",
                x.absolute_altitude_m, x.relative_altitude_m, x.gimbal_roll_deg, x.gimbal_yaw_deg,
                x.gimbal_pitch_deg, x.flight_roll_deg, x.flight_yaw_deg, x.flight_pitch_deg);
  std::string packet =
      "<?xpacket begin=\"\xEF\xBB\xBF\" id=\"W5M0MpCehiHzreSzNTczkc9d\"?>\n"
      "<x:xmpmeta xmlns:x=\"adobe:ns:meta/\">\n"
      " <rdf:RDF xmlns:rdf=\"http://www.w3.org/1999/02/22-rdf-syntax-ns#\">\n"
      "  <rdf:Description rdf:about=\"\"\n"
      "   xmlns:drone-dji=\"http://www.dji.com/drone-dji/1.0/\"\n";
  packet += attributes;
  packet += "/>\n </rdf:RDF>\n</x:xmpmeta>\n<?xpacket end=\"w\"?>";
  // The namespace URI and its NUL identify an XMP APP1 segment.
  const std::string payload = std::string("http://ns.adobe.com/xap/1.0/") + '\0' + packet;
  return std::vector<uint8_t>(payload.begin(), payload.end());
}

}  // namespace asbuilt::synth
