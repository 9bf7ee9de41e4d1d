#pragma once
// NLopt's algorithm names as text (studies/ may not link NLopt): the calibrate block is
// validated against them at submit. The list is NLopt 2.7's nlopt_algorithm enum
// (nlopt.h, NLOPT_GN_DIRECT .. NLOPT_GN_AGS) without the NLOPT_ prefix.
#include <span>
#include <string_view>

namespace demcal::studies {

std::span<const std::string_view> nlopt_algorithm_names();
bool is_nlopt_algorithm(std::string_view name);
// LD_* and GD_* need the objective's gradient, which a simulation does not give.
bool nlopt_needs_gradient(std::string_view name);
// G_MLSL, G_MLSL_LDS, AUGLAG, AUGLAG_EQ refuse to run without a local optimizer.
bool nlopt_requires_local(std::string_view name);
// Those plus GN_MLSL, GN_MLSL_LDS, LN_AUGLAG, LN_AUGLAG_EQ, which accept one.
bool nlopt_accepts_local(std::string_view name);

}  // namespace demcal::studies
