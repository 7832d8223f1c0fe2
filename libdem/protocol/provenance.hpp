#pragma once
// The JSON details of the events that open a run or a segment of it: who ran which code where.
#include "libdem/core/run_parameters.hpp"
#include "libdem/format/json_text.hpp"
#include "libdem/format/records.hpp"

#include <string>

namespace dem {

std::string hostName();
/// `created`: the scene's place in the file, the resolved parameters, the code and the host.
Json createdDetail(const RunFileMetadata& meta, const RunParameters& params);
/// `created` of a branch: as createdDetail, and the file and checkpoint it branched from.
Json branchedDetail(const RunFileMetadata& meta, const RunParameters& params,
                    const std::string& from_file, std::size_t checkpoint);
/// `restarted`: the checkpoint continued, its step, the code and the host.
Json restartedDetail(const RunFileMetadata& meta, std::size_t checkpoint, std::int64_t step);

} // namespace dem
