// The camera truth of a synthetic photo set (schema
// "asbuilt.synth.uav_cameras", version 1): cameras.json beside the images.
// Local frame = ENU around site_origin (see uav_image_set.h); COLMAP pose
// conventions (see uav_camera.h). Doubles with round-trip precision.
//
// {
//   "schema": "asbuilt.synth.uav_cameras", "version": 1, "seed": 7,
//   "frame": "<one-line description of the frames>",
//   "site_origin": {"latitude_deg", "longitude_deg", "height_m"},  // local (0,0,0)
//   "scene_origin": [x, y, z],          // truth.json coordinates = local + this
//   "gps_noise": {"horizontal_sigma_m", "vertical_sigma_m"}, "gps_written": true,
//   "camera": {"make", "model", "width", "height", "focal_length_mm",
//              "sensor_width_mm", "sensor_height_mm", "focal_length_35mm",
//              "colmap_model": "PINHOLE" | "RADIAL", "fx", "fy", "cx", "cy",
//              "k1", "k2", "K": [[3], [3], [3]]},
//   "images": [{"file": "images/IMG_0001.jpg", "name": "IMG_0001.jpg", "leg",
//               "R": [[3], [3], [3]], "t": [3],          // x_cam = R x_local + t
//               "qvec": [w, x, y, z],                    // R as COLMAP's quaternion
//               "centre": [3],                           // local = ENU metres
//               "yaw_deg", "pitch_deg", "roll_deg",
//               "true_gps": {"latitude_deg", "longitude_deg", "height_m"},
//               "gps": {...},                            // as written to the EXIF
//               "gps_local": [3],                        // the written GPS in the local frame
//               "date_time": "2026:12:12 10:00:03"}, ...]
// }
// Readers ignore unknown members.
#pragma once

#include <string>
#include <string_view>

#include "core/common/error.h"
#include "core/synth/uav_image_set.h"

namespace asbuilt::synth {

inline constexpr std::string_view kUavCamerasSchema = "asbuilt.synth.uav_cameras";
inline constexpr int kUavCamerasVersion = 1;

std::string UavCamerasToJson(const UavImageSet& set);
// Atomic (temporary file + rename); kIoError names the file.
Status WriteUavCamerasJson(const UavImageSet& set, const std::string& path);

// kInvalidData naming the source and the byte (syntax) or the member path
// ("cameras.json: images[3].R: expected 3 rows of 3 numbers").
Result<UavImageSet> ParseUavCamerasJson(std::string_view text, std::string_view source_name);
// kNotFound / kIoError when the file cannot be read. out_dir is set to the
// file's folder.
Result<UavImageSet> ReadUavCamerasJson(const std::string& path);

}  // namespace asbuilt::synth
