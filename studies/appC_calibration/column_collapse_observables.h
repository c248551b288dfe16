// column_collapse_observables.h -- what the column-collapse study measures on its final pile
// (thesis App. C.1): the angle of repose from side silhouettes, as the experiment's photograph
// of the pile does, plus the pile height and run-out.
#ifndef STUDIES_APPC_CALIBRATION_COLUMN_COLLAPSE_OBSERVABLES_H_
#define STUDIES_APPC_CALIBRATION_COLUMN_COLLAPSE_OBSERVABLES_H_

#include <map>
#include <string>

#include "absl/status/statusor.h"
#include "granular/io/snapshot.h"

namespace granular {

// Side-view silhouette rule: project the free particles onto the x-z (and y-z) plane, take the
// highest particle top z + r in bins one mean diameter wide, and fit a straight line to each
// flank's bins whose silhouette lies between 20% and 80% of the pile height (this excludes the
// rounded crest and the one-grain-thick toe); a flank runs from the crest outwards and ends at
// its toe, the first bin below 20%, so beads strewn beyond it do not count. theta_r is the
// mean of the four flank angles. The same flanks are also fitted on their lower (20-50%) and
// upper (50-90%) halves (angle_of_repose_{lower,upper}_half_deg, when every half has >= 3 bins),
// since the thesis does not say which part of the photographed slope it read.
// Heights are measured from the pile's base as a photograph of it shows: the mean top (z + r)
// of the fixed (glued) beads under it, or `plate_z` [m] when there are none. Measured from the
// bare plate instead, the first free layer resting on the glued beads (~2 d above the plate)
// enters the 20% window and the long one-grain tail flattens the fit: at paper scale
// (16,000 beads, mu_r = 0.07) 9.1 deg from the plate against 11.0 deg from the glued layer.
absl::StatusOr<std::map<std::string, double>> ColumnCollapseObservables(const Snapshot& final,
                                                                        double plate_z,
                                                                        double mean_diameter);

}  // namespace granular

#endif  // STUDIES_APPC_CALIBRATION_COLUMN_COLLAPSE_OBSERVABLES_H_
