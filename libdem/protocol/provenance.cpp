#include "libdem/protocol/provenance.hpp"

#include <unistd.h>

namespace dem {

std::string hostName() {
    char buf[256] = {};
    if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
    return buf;
}

Json createdDetail(const RunFileMetadata& meta, const RunParameters& params) {
    return Json{{"scene", "/parameters/scene"},
                {"parameters", parametersToText(params)},
                {"version", meta.creator_version},
                {"build_type", meta.build_type},
                {"host", hostName()}};
}

Json branchedDetail(const RunFileMetadata& meta, const RunParameters& params,
                    const std::string& from_file, std::size_t checkpoint) {
    return Json{{"branched_from", from_file},
                {"checkpoint", checkpoint},
                {"parameters", parametersToText(params)},
                {"version", meta.creator_version},
                {"build_type", meta.build_type},
                {"host", hostName()}};
}

Json restartedDetail(const RunFileMetadata& meta, std::size_t checkpoint, std::int64_t step) {
    return Json{{"checkpoint", checkpoint},
                {"step", step},
                {"version", meta.creator_version},
                {"build_type", meta.build_type},
                {"host", hostName()}};
}

} // namespace dem
