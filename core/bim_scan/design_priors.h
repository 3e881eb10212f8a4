// What ExtractMepComponents takes from the design: sizes to expect (the
// radius range of the cylinder search) and, per fitting, its centre-to-port
// distances, which set where a found fitting's legs end (the paper's
// "known parameters of pipeline connectors"). Never positions of pipes:
// those come from the points. Local coordinates of the scan.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/bim/design_model.h"

namespace asbuilt::bim_scan {

struct FittingPrior {
  bim::FittingKind kind = bim::FittingKind::kOther;
  bool duct = false;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // local
  double main_half = 0.0;                            // half the main section (radius, half of max side)
  std::vector<Eigen::Vector3d> port_offsets;         // port - centre
  double bend_radius = 0.0;                          // elbows, where the design says
};

struct MepPriors {
  double min_pipe_radius = 0.01, max_pipe_radius = 0.4;
  double min_duct_side = 0.08, max_duct_side = 2.5;  // width or height of a rectangular section
  std::vector<Eigen::Vector2d> duct_sections;          // (width, height) of the design's rectangular sections
  std::vector<FittingPrior> fittings;
};

double HalfSize(const bim::DesignSection& s);

// `origin`: the scan's origin (design global minus origin = local).
MepPriors PriorsFrom(const bim::DesignModel& design, const Eigen::Vector3d& origin);

// The design fitting of `kind` (pipe or duct) nearest to `centre` within
// `max_distance`, whose main section is within 30 % of `half`; nullptr if none.
const FittingPrior* NearestFitting(const MepPriors& priors, bim::FittingKind kind, bool duct,
                                   const Eigen::Vector3d& centre, double half, double max_distance);

}  // namespace asbuilt::bim_scan
