#pragma once
// Byte encoding of a PointJob (point id, scenario, resolved parameters, limits, where its
// files go), for the process that owns the database to hand a point to a worker in another
// process: a long-lived ProcessPool worker (through outcome_codec's job frame) or an MPI rank. Like outcome_codec, raw host-endian values with length prefixes (both ends are the
// same build); parameter values travel as their exact bits, so a point run from a decoded job
// repeats the results of the same job run locally bit for bit.
#include <optional>
#include <string>
#include <string_view>

#include "runner/executor.h"

namespace demcal::runner {

std::string encode_job(const PointJob& job);
// nullopt, with *error set, for bytes that are not a complete job.
std::optional<PointJob> decode_job(std::string_view bytes, std::string* error);

}  // namespace demcal::runner
