#include "studies/nlopt_algorithms.h"

#include <algorithm>
#include <array>

namespace demcal::studies {
namespace {

// NLopt 2.7.1, nlopt.h: enum nlopt_algorithm in declaration order, NLOPT_ prefix removed.
constexpr std::array<std::string_view, 44> kNames{
    "GN_DIRECT",       "GN_DIRECT_L",       "GN_DIRECT_L_RAND",   "GN_DIRECT_NOSCAL",
    "GN_DIRECT_L_NOSCAL", "GN_DIRECT_L_RAND_NOSCAL", "GN_ORIG_DIRECT", "GN_ORIG_DIRECT_L",
    "GD_STOGO",        "GD_STOGO_RAND",     "LD_LBFGS_NOCEDAL",   "LD_LBFGS",
    "LN_PRAXIS",       "LD_VAR1",           "LD_VAR2",            "LD_TNEWTON",
    "LD_TNEWTON_RESTART", "LD_TNEWTON_PRECOND", "LD_TNEWTON_PRECOND_RESTART", "GN_CRS2_LM",
    "GN_MLSL",         "GD_MLSL",           "GN_MLSL_LDS",        "GD_MLSL_LDS",
    "LD_MMA",          "LN_COBYLA",         "LN_NEWUOA",          "LN_NEWUOA_BOUND",
    "LN_NELDERMEAD",   "LN_SBPLX",          "LN_AUGLAG",          "LD_AUGLAG",
    "LN_AUGLAG_EQ",    "LD_AUGLAG_EQ",      "LN_BOBYQA",          "GN_ISRES",
    "AUGLAG",          "AUGLAG_EQ",         "G_MLSL",             "G_MLSL_LDS",
    "LD_SLSQP",        "LD_CCSAQ",          "GN_ESCH",            "GN_AGS",
};

bool one_of(std::string_view name, std::initializer_list<std::string_view> names) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

}  // namespace

std::span<const std::string_view> nlopt_algorithm_names() { return kNames; }

bool is_nlopt_algorithm(std::string_view name) {
  return std::find(kNames.begin(), kNames.end(), name) != kNames.end();
}

bool nlopt_needs_gradient(std::string_view name) {
  return name.starts_with("LD_") || name.starts_with("GD_");
}

bool nlopt_requires_local(std::string_view name) {
  return one_of(name, {"G_MLSL", "G_MLSL_LDS", "AUGLAG", "AUGLAG_EQ"});
}

bool nlopt_accepts_local(std::string_view name) {
  return nlopt_requires_local(name) ||
         one_of(name, {"GN_MLSL", "GN_MLSL_LDS", "LN_AUGLAG", "LN_AUGLAG_EQ"});
}

}  // namespace demcal::studies
