#include "server/nbv/gains/visible_surface.h"

namespace save::planner {

GainMetricInfo VisibleSurfaceGain() {
  return GainMetricOf<VisibleSurface>("visible-surface",
                                      "distinct unknown voxels of the box the rays meet first: surface a view can add");
}

}  // namespace save::planner
