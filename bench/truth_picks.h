// Where a user clicks on the straight pipes of a generated scene: on the
// side of the pipe facing the nearest scanner station, at given fractions
// of its length, at a scanned point of that pipe (synth ground truth and
// the scan's per-point object ids).
#pragma once

#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/fitting/cylinder.h"
#include "core/synth/ground_truth.h"

namespace asbuilt::bench {

struct TruthPipe {
  int32_t object_id = 0;
  std::string name, nominal, standard;
  Cylinder axis;   // local coordinates; point = the start circle's centre
  double length = 0.0;
  std::vector<Eigen::Vector3d> clicks;  // local; in the order of the fractions that had points
};

struct ClickOptions {
  std::vector<double> fractions = {0.35, 0.65};  // along the pipe, first to try first
  size_t max_clicks = 2;                         // per pipe
  double min_nps_in = 0.5, max_nps_in = 24.0;    // nominal pipe sizes taken (inches)
  double min_length_m = 0.5;
  // A click is the pipe's scanned point nearest the surface point facing
  // the station; taken only when that point is within this distance (else
  // the spot is hidden, and a user would click elsewhere).
  double max_miss_m = 0.02;
};

// Straight catalog pipes (ObjectType::kPipe with a cylinder and a nominal
// size in range) that got at least one click. `stations` are local.
std::vector<TruthPipe> ClicksOnTruthPipes(const PointCloud& cloud, const synth::SceneTruth& truth,
                                          std::span<const Eigen::Vector3d> stations, const ClickOptions& options);

}  // namespace asbuilt::bench
