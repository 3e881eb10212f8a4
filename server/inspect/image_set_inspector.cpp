#include "server/inspect/image_set_inspector.h"

#include <set>
#include <string>

#include "asbuilt/v1/datasets.pb.h"
#include "core/image/exif_reader.h"
#include "core/image/image_archive.h"
#include "server/inspect/content_sniffer.h"
#include "server/inspect/utf8_text.h"

namespace asbuilt::inspect {

namespace {

constexpr std::string_view kExpected = "an image archive (tar, tar.gz or zip of JPEG images)";

bool IsArchiveContent(ContentKind kind) {
  return kind == ContentKind::kTar || kind == ContentKind::kGzip || kind == ContentKind::kZip;
}

// Hidden files and macOS resource forks carry image extensions but no image.
bool IsHiddenMember(std::string_view name) {
  size_t start = 0;
  while (start <= name.size()) {
    const size_t end = std::min(name.find('/', start), name.size());
    const std::string_view component = name.substr(start, end - start);
    if (!component.empty() && (component.front() == '.' && component != "." && component != "..")) return true;
    if (component == "__MACOSX") return true;
    start = end + 1;
  }
  return false;
}

struct Summary {
  uint32_t images = 0, with_gps = 0;
  uint32_t width = 0, height = 0;
  bool sizes_differ = false;
  std::set<std::string> cameras;
  std::vector<std::string> without_gps;
};

void Add(Summary& s, const std::string& member, const image::ExifInfo& info) {
  if (s.images == 0) {
    s.width = info.width;
    s.height = info.height;
  } else if (info.width != s.width || info.height != s.height) {
    s.sizes_differ = true;
  }
  ++s.images;
  if (info.gps) {
    ++s.with_gps;
  } else if (s.without_gps.size() < kMaxListedImagesWithoutGps) {
    s.without_gps.push_back(SanitizeUtf8(member));
  }
  const std::string camera = info.CameraName();
  if (!camera.empty()) s.cameras.insert(SanitizeUtf8(camera));
}

}  // namespace

Result<v1::DatasetMetadata> InspectImageSet(const std::filesystem::path& file, const Progress& progress) {
  auto content = SniffContent(file);
  if (!content.ok()) return content.error();
  if (*content == ContentKind::kEmpty) {
    return MakeError(ErrorCode::kInvalidData, file.string() + ": byte 0: file is empty");
  }
  if (!IsArchiveContent(*content)) return WrongKindError(file, *content, kExpected);
  auto opened = image::ArchiveReader::Open(file, progress);
  if (!opened.ok()) return opened.error();
  image::ArchiveReader& reader = **opened;
  Summary summary;
  while (true) {
    auto more = reader.Next();
    if (!more.ok()) return more.error();
    if (!*more) break;
    const image::ArchiveMember& member = reader.member();
    if (!member.regular() || !image::IsImageName(member.name) || IsHiddenMember(member.name)) continue;
    auto bytes = reader.ReadAll(image::kMaxImageBytes);
    if (!bytes.ok()) return bytes.error();
    auto info = image::ReadExifBytes(*bytes, file.string() + ": member '" + member.name + "'");
    if (!info.ok()) return info.error();
    Add(summary, member.name, *info);
  }
  if (summary.images == 0) {
    return MakeError(ErrorCode::kInvalidData,
                     "no JPEG images in archive " + file.string() +
                         " (no member ends .jpg, .jpeg, .png, .tif or .tiff)");
  }
  v1::DatasetMetadata metadata;
  metadata.set_format(std::string(image::ArchiveFormatName(reader.format())));
  v1::ImageSetMetadata* m = metadata.mutable_image_set();
  m->set_image_count(summary.images);
  m->set_images_with_gps(summary.with_gps);
  m->set_width(summary.sizes_differ ? 0 : summary.width);
  m->set_height(summary.sizes_differ ? 0 : summary.height);
  for (const std::string& camera : summary.cameras) m->add_camera_models(camera);
  for (const std::string& name : summary.without_gps) m->add_images_without_gps(name);
  if (!progress.Update("inspect", 1.0)) return MakeError(ErrorCode::kCancelled, "cancelled");
  return metadata;
}

}  // namespace asbuilt::inspect
