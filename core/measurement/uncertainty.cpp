#include "core/measurement/uncertainty.h"

#include <cmath>
#include <vector>

namespace asbuilt {

PlaneFit PerturbPlane(const PlaneFit& plane, int parameter, double sigmas) {
  PlaneFit p = plane;
  if (parameter == 0) {
    p.centroid += sigmas * plane.offset_sigma() * plane.normal;
  } else {
    const Eigen::Vector3d& axis = parameter == 1 ? plane.axis1 : plane.axis2;
    const double tilt = sigmas * (parameter == 1 ? plane.tilt1_sigma() : plane.tilt2_sigma());
    p.normal = (plane.normal + std::tan(tilt) * axis).normalized();
  }
  p.d = -p.normal.dot(p.centroid);
  return p;
}

double PropagateSigma(std::span<const PlaneFit> planes, const PlaneFunction& f) {
  std::vector<PlaneFit> work(planes.begin(), planes.end());
  double variance = 0.0;
  for (size_t i = 0; i < work.size(); ++i) {
    for (int parameter = 0; parameter < 3; ++parameter) {
      work[i] = PerturbPlane(planes[i], parameter, 1.0);
      const double up = f(work);
      work[i] = PerturbPlane(planes[i], parameter, -1.0);
      const double down = f(work);
      work[i] = planes[i];
      const double slope = 0.5 * (up - down);
      if (std::isfinite(slope)) variance += slope * slope;
    }
  }
  return std::sqrt(variance);
}

}  // namespace asbuilt
