// verify/src/rng.h — the random stream of the verify/ generators: the split-mix stream of
// nusselt/test_support/split_mix.h under the names the generators use. A case is a function of
// (seed, index, stream tag) alone (SplitMixStream(seed, index, tag)).
#pragma once

#include "nusselt/test_support/split_mix.h"

namespace nusselt::verify {

using SplitMixStream = test_support::SplitMix64;

}  // namespace nusselt::verify
