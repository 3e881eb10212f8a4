#include "core/reconstruction/colmap_model.h"

#include <fmt/format.h>

#include <bit>
#include <cstring>
#include <fstream>

#include "core/io/base/file_writer.h"

namespace asbuilt::reconstruction {
namespace {

static_assert(std::endian::native == std::endian::little, "COLMAP's files are little endian, as is this host");

// A whole model file in memory (they are small next to the images) read
// front to back, so every error can name its byte offset.
class ByteCursor {
 public:
  ByteCursor(std::vector<char> bytes, std::string name) : bytes_(std::move(bytes)), name_(std::move(name)) {}

  template <typename T>
  Status Read(T& value, std::string_view what) {
    if (bytes_.size() - offset_ < sizeof(T)) return Truncated(what);
    std::memcpy(&value, bytes_.data() + offset_, sizeof(T));
    offset_ += sizeof(T);
    return Status::Ok();
  }
  Status ReadString(std::string& value, std::string_view what) {
    const void* end = std::memchr(bytes_.data() + offset_, '\0', bytes_.size() - offset_);
    if (end == nullptr) return Truncated(what);
    const size_t n = static_cast<const char*>(end) - (bytes_.data() + offset_);
    value.assign(bytes_.data() + offset_, n);
    offset_ += n + 1;
    return Status::Ok();
  }
  // A count of `item_bytes`-sized records must fit in what is left: a
  // corrupt count never becomes a huge allocation.
  Status CheckCount(uint64_t count, size_t item_bytes, std::string_view what) const {
    if (item_bytes > 0 && count > (bytes_.size() - offset_) / item_bytes) {
      return Invalid(fmt::format("{} count {} exceeds the file", what, count));
    }
    return Status::Ok();
  }
  Error Invalid(std::string_view reason) const {
    return MakeError(ErrorCode::kInvalidData, fmt::format("{}: byte {}: {}", name_, offset_, reason));
  }
  bool at_end() const { return offset_ == bytes_.size(); }

 private:
  Error Truncated(std::string_view what) const { return Invalid(fmt::format("file ends inside {}", what)); }
  std::vector<char> bytes_;
  std::string name_;
  size_t offset_ = 0;
};

Result<ByteCursor> OpenFile(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    return MakeError(ErrorCode::kNotFound, fmt::format("{}: no such model file", file.string()));
  }
  std::ifstream in(file, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return MakeError(ErrorCode::kIoError, fmt::format("{}: read failed", file.string()));
  return ByteCursor(std::move(bytes), file.string());
}

#define ASBUILT_TRY(expr)              \
  do {                                 \
    if (auto st_ = (expr); !st_.ok()) return st_.error(); \
  } while (0)

Status ReadCameras(ByteCursor& in, ColmapModel& model) {
  uint64_t count = 0;
  ASBUILT_TRY(in.Read(count, "the camera count"));
  ASBUILT_TRY(in.CheckCount(count, 24, "camera"));
  for (uint64_t i = 0; i < count; ++i) {
    ColmapCamera camera;
    ASBUILT_TRY(in.Read(camera.id, "a camera id"));
    ASBUILT_TRY(in.Read(camera.model_id, "a camera model"));
    const size_t n = CameraModelParamCount(camera.model_id);
    if (n == 0) return in.Invalid(fmt::format("camera {}: unknown camera model {}", camera.id, camera.model_id));
    ASBUILT_TRY(in.Read(camera.width, "a camera width"));
    ASBUILT_TRY(in.Read(camera.height, "a camera height"));
    camera.params.resize(n);
    for (double& p : camera.params) ASBUILT_TRY(in.Read(p, "camera parameters"));
    if (!model.cameras.emplace(camera.id, camera).second) return in.Invalid(fmt::format("camera {} twice", camera.id));
  }
  return Status::Ok();
}

Status ReadImage(ByteCursor& in, ColmapModel& model) {
  ColmapImage image;
  double q[4];
  double t[3];
  ASBUILT_TRY(in.Read(image.id, "an image id"));
  for (double& v : q) ASBUILT_TRY(in.Read(v, "an image rotation"));
  for (double& v : t) ASBUILT_TRY(in.Read(v, "an image translation"));
  ASBUILT_TRY(in.Read(image.camera_id, "an image's camera id"));
  ASBUILT_TRY(in.ReadString(image.name, "an image name"));
  image.rotation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  image.translation = Eigen::Vector3d(t[0], t[1], t[2]);
  if (!model.cameras.contains(image.camera_id)) {
    return in.Invalid(fmt::format("image {} ({}) names unknown camera {}", image.id, image.name, image.camera_id));
  }
  uint64_t points = 0;
  ASBUILT_TRY(in.Read(points, "an image's observation count"));
  ASBUILT_TRY(in.CheckCount(points, 24, "observation"));
  image.observations.resize(points);
  for (ColmapObservation& o : image.observations) {
    ASBUILT_TRY(in.Read(o.xy.x(), "an observation"));
    ASBUILT_TRY(in.Read(o.xy.y(), "an observation"));
    ASBUILT_TRY(in.Read(o.point3d_id, "an observation's point id"));
  }
  const uint32_t id = image.id;
  if (!model.images.emplace(id, std::move(image)).second) return in.Invalid(fmt::format("image {} twice", id));
  return Status::Ok();
}

Status ReadImages(ByteCursor& in, ColmapModel& model) {
  uint64_t count = 0;
  ASBUILT_TRY(in.Read(count, "the image count"));
  ASBUILT_TRY(in.CheckCount(count, 69, "image"));
  for (uint64_t i = 0; i < count; ++i) ASBUILT_TRY(ReadImage(in, model));
  return Status::Ok();
}

Status ReadPoints(ByteCursor& in, ColmapModel& model) {
  uint64_t count = 0;
  ASBUILT_TRY(in.Read(count, "the point count"));
  ASBUILT_TRY(in.CheckCount(count, 43, "point"));
  for (uint64_t i = 0; i < count; ++i) {
    ColmapPoint3d p;
    ASBUILT_TRY(in.Read(p.id, "a point id"));
    for (int k = 0; k < 3; ++k) ASBUILT_TRY(in.Read(p.xyz[k], "a point position"));
    for (uint8_t& c : p.rgb) ASBUILT_TRY(in.Read(c, "a point colour"));
    ASBUILT_TRY(in.Read(p.error, "a point error"));
    uint64_t track = 0;
    ASBUILT_TRY(in.Read(track, "a track length"));
    ASBUILT_TRY(in.CheckCount(track, 8, "track element"));
    p.track.resize(track);
    for (ColmapTrackElement& e : p.track) {
      ASBUILT_TRY(in.Read(e.image_id, "a track element"));
      ASBUILT_TRY(in.Read(e.point2d_index, "a track element"));
    }
    const uint64_t id = p.id;
    if (!model.points.emplace(id, std::move(p)).second) return in.Invalid(fmt::format("point {} twice", id));
  }
  return Status::Ok();
}

using Reader = Status (*)(ByteCursor&, ColmapModel&);

Status ReadOne(const std::filesystem::path& file, Reader reader, ColmapModel& model) {
  auto cursor = OpenFile(file);
  if (!cursor.ok()) return cursor.error();
  ASBUILT_TRY(reader(*cursor, model));
  if (!cursor->at_end()) return cursor->Invalid("data after the last record");
  return Status::Ok();
}

template <typename T>
void Put(io::FileWriter& out, const T& value) {
  out.WritePod(value);
}

Status WriteCameras(const ColmapModel& model, const std::filesystem::path& file) {
  auto out = io::FileWriter::Create(file.string());
  if (!out.ok()) return out.error();
  Put(**out, static_cast<uint64_t>(model.cameras.size()));
  for (const auto& [id, c] : model.cameras) {
    Put(**out, id);
    Put(**out, c.model_id);
    Put(**out, c.width);
    Put(**out, c.height);
    for (double p : c.params) Put(**out, p);
  }
  return (*out)->Commit();
}

Status WriteImages(const ColmapModel& model, const std::filesystem::path& file) {
  auto out = io::FileWriter::Create(file.string());
  if (!out.ok()) return out.error();
  Put(**out, static_cast<uint64_t>(model.images.size()));
  for (const auto& [id, image] : model.images) {
    Put(**out, id);
    const Eigen::Quaterniond& q = image.rotation;
    for (double v : {q.w(), q.x(), q.y(), q.z()}) Put(**out, v);
    for (int k = 0; k < 3; ++k) Put(**out, image.translation[k]);
    Put(**out, image.camera_id);
    (*out)->Write(image.name.c_str(), image.name.size() + 1);
    Put(**out, static_cast<uint64_t>(image.observations.size()));
    for (const ColmapObservation& o : image.observations) {
      Put(**out, o.xy.x());
      Put(**out, o.xy.y());
      Put(**out, o.point3d_id);
    }
  }
  return (*out)->Commit();
}

Status WritePoints(const ColmapModel& model, const std::filesystem::path& file) {
  auto out = io::FileWriter::Create(file.string());
  if (!out.ok()) return out.error();
  Put(**out, static_cast<uint64_t>(model.points.size()));
  for (const auto& [id, p] : model.points) {
    Put(**out, id);
    for (int k = 0; k < 3; ++k) Put(**out, p.xyz[k]);
    (*out)->Write(p.rgb, 3);
    Put(**out, p.error);
    Put(**out, static_cast<uint64_t>(p.track.size()));
    for (const ColmapTrackElement& e : p.track) {
      Put(**out, e.image_id);
      Put(**out, e.point2d_index);
    }
  }
  return (*out)->Commit();
}

}  // namespace

size_t CameraModelParamCount(int32_t model_id) {
  static constexpr size_t kCounts[] = {3, 4, 4, 5, 8, 8, 12, 5, 4, 5, 12};
  if (model_id < 0 || model_id >= static_cast<int32_t>(std::size(kCounts))) return 0;
  return kCounts[model_id];
}

std::string_view CameraModelName(int32_t model_id) {
  static constexpr std::string_view kNames[] = {
      "SIMPLE_PINHOLE", "PINHOLE", "SIMPLE_RADIAL", "RADIAL", "OPENCV", "OPENCV_FISHEYE",
      "FULL_OPENCV", "FOV", "SIMPLE_RADIAL_FISHEYE", "RADIAL_FISHEYE", "THIN_PRISM_FISHEYE"};
  if (model_id < 0 || model_id >= static_cast<int32_t>(std::size(kNames))) return {};
  return kNames[model_id];
}

double ColmapModel::MeanReprojectionError() const {
  double sum = 0.0;
  size_t n = 0;
  for (const auto& [id, p] : points) {
    sum += p.error * static_cast<double>(p.track.size());
    n += p.track.size();
  }
  return n == 0 ? 0.0 : sum / static_cast<double>(n);
}

size_t ColmapModel::ObservationCount() const {
  size_t n = 0;
  for (const auto& [id, p] : points) n += p.track.size();
  return n;
}

Result<ColmapModel> ReadColmapModel(const std::filesystem::path& dir) {
  ColmapModel model;
  ASBUILT_TRY(ReadOne(dir / "cameras.bin", ReadCameras, model));
  ASBUILT_TRY(ReadOne(dir / "images.bin", ReadImages, model));
  ASBUILT_TRY(ReadOne(dir / "points3D.bin", ReadPoints, model));
  return model;
}

Status WriteColmapModel(const ColmapModel& model, const std::filesystem::path& dir) {
  ASBUILT_TRY(WriteCameras(model, dir / "cameras.bin"));
  ASBUILT_TRY(WriteImages(model, dir / "images.bin"));
  ASBUILT_TRY(WritePoints(model, dir / "points3D.bin"));
  return Status::Ok();
}

#undef ASBUILT_TRY

}  // namespace asbuilt::reconstruction
