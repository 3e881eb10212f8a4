// The parts every hand-written IFC4 file of AsBuilt shares: numbered
// DATA-section instances, placements, the project with its units and
// contexts (optionally georeferenced by IfcMapConversion), the spatial
// structure (site > building > storey) and the header. The pipe writer
// (ifc4_pipe_writer.h) and the MEP design writer (ifc4_mep_design_writer.h)
// build their files on it, so both keep the same georeferencing rules:
// placements local to IfcProjectInfo::origin, GlobalIds from guid_key, reals
// that read back to the same double.
#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/error.h"

namespace asbuilt::bim {

struct IfcProjectInfo {
  std::string project_name = "AsBuilt pipes";
  std::string site_name = "Site";
  std::string building_name = "Building";
  std::string storey_name = "As-built";
  // Placements are written relative to this point (global, metres).
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  // "EPSG:32633" (or any CRS name): written as IfcProjectedCRS +
  // IfcMapConversion; empty: the origin becomes the site placement.
  std::string crs;
  // Seeds every GlobalId (use something stable per dataset/job, not a time):
  // the same key and input give byte-identical files.
  std::string guid_key = "asbuilt";
  // FILE_NAME time stamp, ISO 8601; empty writes 1970-01-01T00:00:00 so the
  // file stays deterministic.
  std::string timestamp;
  std::string file_name = "pipes.ifc";  // FILE_NAME name field
};

// kInvalidArgument for a non-finite origin or text that is not UTF-8.
Status CheckProjectInfo(const IfcProjectInfo& info);

class Ifc4TextBuilder {
 public:
  explicit Ifc4TextBuilder(const IfcProjectInfo& info) : info_(info) {}

  // Appends "#n=entity;" and returns n.
  int Add(std::string_view entity);

  static std::string Ref(int id);
  static std::string List(const std::vector<int>& ids);
  static std::string Real(double v);
  static std::string Triple(const Eigen::Vector3d& v);
  // A quoted STEP string; the text must have been checked (CheckText).
  static std::string Quote(std::string_view text);
  // kInvalidArgument "<what>: ..." when `text` is not valid UTF-8.
  static Status CheckText(std::string_view what, std::string_view text);
  // The quoted GlobalId of guid_key + "/" + role.
  std::string Guid(std::string_view role) const;

  int Point(const Eigen::Vector3d& p);
  int Direction(const Eigen::Vector3d& d);
  int Placement3d(const Eigen::Vector3d& location, const Eigen::Vector3d& z, const Eigen::Vector3d& x);
  // parent 0: no parent ($).
  int LocalPlacement(int parent, int axes);

  // Units (metre, m2, m3, radian), the model and body contexts, IfcProject,
  // and the CRS + map conversion when info.crs is set.
  void WriteProject();
  // Site (carrying the origin without a CRS), building, storey, aggregated.
  void WriteSpatialStructure();

  int metre() const { return metre_; }
  int body_context() const { return body_context_; }
  int storey() const { return storey_; }
  int storey_placement() const { return storey_placement_; }
  const IfcProjectInfo& info() const { return info_; }

  // HEADER + DATA + trailer.
  std::string Finish() const;

 private:
  const IfcProjectInfo& info_;
  std::string data_;
  int next_ = 1;
  int metre_ = 0, context_ = 0, body_context_ = 0, project_ = 0;
  int storey_placement_ = 0, storey_ = 0;
};

// A unit vector perpendicular to d (unit), from the world axis least
// aligned with it, so an element's local X is deterministic.
Eigen::Vector3d IfcPerpendicular(const Eigen::Vector3d& d);

}  // namespace asbuilt::bim
