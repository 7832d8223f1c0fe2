#pragma once
// The one way a run file changes on disk: a writer works on a private copy beside it
// (`path.partial`), and a commit syncs that copy and renames it over `path`, then syncs the folder.
// A process killed at any instant leaves `path` exactly as of its last commit.
#include <string>

namespace dem {

/// The private working copy of `path`.
std::string workingCopyOf(const std::string& path);
/// Makes the (closed) working copy the file at `path`: fsync, rename, fsync of the folder.
/// Throws h5::H5Error naming the file when any step fails (a full disk among them).
void replaceWithWorkingCopy(const std::string& path);
/// A fresh working copy of the committed `path`, replacing any stale one a crashed writer left.
void makeWorkingCopy(const std::string& path);
/// Removes the working copy of `path`, if any (uncommitted work is dropped).
void dropWorkingCopy(const std::string& path);

} // namespace dem
