// The poles a design gets when none are given: the thesis' choice for the structure, scaled
// to the plant by the thesis' own dimensioning argument (5.4.6, 5.5.6): the fed-back gains may
// grow only as far as the quantization of their measurement allows.
#pragma once

#include "design/controller_design.hpp"

namespace slimo::design {

// The thesis' poles for each structure (5.4.6, 5.5.6, 5.7.10.2, 6.10.5, 6.12.2, 6.14.2 b),
// conjugates included; empty for the state-feedback structures, which have no default.
[[nodiscard]] Roots thesis_poles(Structure s);

// The request with its poles and pole_choice set, every other field as given. The thesis'
// poles times the largest scale k <= 1 at which the design is stable and its largest fed-back
// gain takes no more of its quantization maximum than the thesis bench takes with the
// thesis' poles at the same T_E. The rule, in pole_choice: "thesis" (k = 1, as on the bench
// itself), "ceiling" (k = 1 with gains below that share: never faster than the thesis),
// "quantization" (k < 1), "smallest-share" (no k fits: the stable one with the smallest
// share; the analysis warns of the gains). Throws DesignError for a structure without a
// default.
[[nodiscard]] DesignRequest with_default_poles(DesignRequest r);

}  // namespace slimo::design
