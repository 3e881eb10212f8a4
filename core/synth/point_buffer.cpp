#include "core/synth/point_buffer.h"

namespace asbuilt::synth {

namespace {
template <typename T>
void Append(std::vector<T>& to, const std::vector<T>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

ScalarField& FieldFor(PointCloud& cloud, const char* name) {
  if (ScalarField* f = cloud.FindField(name)) return *f;
  return cloud.AddField(name, ScalarType::kInt32);
}
}  // namespace

void AppendBuffers(std::vector<PointBuffer>& buffers, const ChannelRequest& request, PointCloud& cloud,
                   ScanStats& total) {
  size_t n = cloud.size();
  for (const auto& b : buffers) n += b.positions.size();
  cloud.positions().reserve(n);
  // Extra fields are created (sized to the points so far) before any append.
  if (request.part_ids) FieldFor(cloud, kPartIdField);
  if (request.station_ids) FieldFor(cloud, kStationIdField);
  for (auto& b : buffers) {
    Append(cloud.positions(), b.positions);
    Append(cloud.labels(), b.labels);
    Append(cloud.object_ids(), b.object_ids);
    if (request.normals) Append(cloud.normals(), b.normals);
    if (request.colors) Append(cloud.colors(), b.colors);
    if (request.intensity) Append(cloud.intensity(), b.intensity);
    if (request.part_ids) {
      ScalarField& f = FieldFor(cloud, kPartIdField);
      for (int32_t v : b.part_ids) f.Push(v);
    }
    if (request.station_ids) {
      ScalarField& f = FieldFor(cloud, kStationIdField);
      for (int32_t v : b.station_ids) f.Push(v);
    }
    total.rays += b.stats.rays;
    total.points += b.positions.size();
    total.no_return += b.stats.no_return;
    total.grazing_dropped += b.stats.grazing_dropped;
    total.mixed_pixels += b.stats.mixed_pixels;
    total.outliers += b.stats.outliers;
    total.footprint_rays += b.stats.footprint_rays;
    b = PointBuffer{};  // release memory as we go
  }
}

}  // namespace asbuilt::synth
