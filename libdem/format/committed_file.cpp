#include "libdem/format/committed_file.hpp"

#include "libdem/format/h5.hpp"

#include <fcntl.h>
#include <filesystem>
#include <system_error>
#include <unistd.h>

namespace dem {
namespace {

void syncPath(const std::string& path, bool directory) {
    const int fd = ::open(path.c_str(), directory ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
    if (fd < 0) throw h5::H5Error(path + ": cannot open for sync");
    const int rc = ::fsync(fd);
    ::close(fd);
    if (rc != 0 && !directory) throw h5::H5Error(path + ": fsync failed (disk full?)");
}

std::string parentDirectory(const std::string& path) {
    const std::filesystem::path p = std::filesystem::absolute(path).parent_path();
    return p.empty() ? std::string(".") : p.string();
}

} // namespace

std::string workingCopyOf(const std::string& path) {
    return path + ".partial";
}

void replaceWithWorkingCopy(const std::string& path) {
    const std::string work = workingCopyOf(path);
    syncPath(work, false);
    std::error_code ec;
    std::filesystem::rename(work, path, ec);
    if (ec)
        throw h5::H5Error(path + ": cannot replace with the new checkpoint (" + ec.message() + ")");
    syncPath(parentDirectory(path), true);
}

void makeWorkingCopy(const std::string& path) {
    const std::string work = workingCopyOf(path);
    std::error_code ec;
    std::filesystem::remove(work, ec);
    try {
        std::filesystem::copy_file(path, work);
    } catch (const std::exception& e) {
        std::filesystem::remove(work, ec);
        throw h5::H5Error(work + ": cannot make the working copy (" + std::string(e.what()) + ")");
    }
}

void dropWorkingCopy(const std::string& path) {
    std::error_code ec;
    std::filesystem::remove(workingCopyOf(path), ec);
}

} // namespace dem
