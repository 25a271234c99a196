#pragma once

/// @file
/// Optional interface (SDK 3.1): a hard constraint that says what its residual measures, in
/// words and in its own units, naming the bodies or joints concerned. A HardConstraint may also
/// derive from ResidualExplanation; when the relaxation fails ("non-convergent constraints":
/// the solver at its iteration cap on 200 steps in a row) the host finds it with dynamic_cast
/// and puts each hard constraint's explanation in the run's reason, so that the solver's summed
/// residual — which adds quantities of different units — is never the only figure a user
/// reads. A constraint without it is reported by its residual's value and its type.

#include "protoplan/constraint.h"

#include <string>

namespace protoplan::sdk {

/// Mixed into a HardConstraint by a plugin (multiple inheritance); the host only reads it.
class ResidualExplanation {
public:
    virtual ~ResidualExplanation();
    /// What residual(ctx) measures at ctx.state ("2 colliding pairs: \"link_3\" with
    /// \"shelf\", \"wrist_1\" with \"book_2\""; "0.0021 m of distance error, 0.03 rad of angle
    /// error"); empty when the constraint holds. Called from the loop's thread, after the
    /// step's relaxation, with the context the solver used.
    virtual std::string explainResidual(ConstraintContext& ctx) = 0;
};

}  // namespace protoplan::sdk
