// Internal: the one way guidefield writes a file, so that a failure (a full
// disk, a missing folder, a crash) never leaves a half-written one.
#pragma once

#include <string>
#include <string_view>

namespace gf {

// Writes `bytes` (text or binary) to `path`: first to a new temporary file
// beside it (same folder, so the rename cannot cross file systems), flushed
// to disk with fsync, then renamed over `path`. Readers see the old file or
// the new one, never a part. On failure throws RuntimeFailure
// "<path>: cannot write (<step>: <reason>)", removes the temporary file and
// leaves an old file at `path` untouched. Temporary files of `path` left by
// a killed writer are removed first.
void WriteFileAtomically(const std::string& path, std::string_view bytes);

// InputError unless `path` names a regular file (or a link to one):
// "<path>: <missing>" if nothing is there, "<path>: not a regular file (a
// folder, a device or a pipe)" otherwise. Every reader checks this first:
// reading a pipe or a device may block forever or never end.
void RequireRegularFile(const std::string& path, const std::string& missing = "missing file");

// The whole file at `path` as bytes. InputError "<path>: missing file", "not
// a regular file", "cannot open file for reading" or "error while reading
// file" otherwise.
std::string ReadTextFile(const std::string& path);

// Creates `directory` and its parents; throws RuntimeFailure if it cannot.
void MakeDirectories(const std::string& directory);

// An exclusive advisory lock (flock) on `path` (created if missing) for the
// object's lifetime: processes sharing a folder of kept files take it around
// read-merge-write, so that no process's samples are lost to another's
// rename. Throws RuntimeFailure if the lock file cannot be opened.
class FileLock {
 public:
  explicit FileLock(const std::string& path);
  ~FileLock();
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  int fd_ = -1;
};

// The files one command writes into `directory`, made all or nothing. The
// writer puts them into Dir(), a new folder of this object's own (beside
// `directory` if that does not exist yet, else hidden inside it); Commit()
// moves them into `directory`, replacing files of the same name. Destroyed
// without Commit (an exception on the way), it removes what it staged: on
// failure nothing new remains. Commit of a new folder is one rename; into an
// existing one it is one rename per entry, so a crash during it can leave a
// part (never a torn file: each file was whole before it moved). A staging
// folder left by a killed process is removed by the next StagedFolder for
// the same place.
class StagedFolder {
 public:
  explicit StagedFolder(std::string directory);
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  // Where to write now.
  const std::string& Dir() const { return staging_; }
  // Where the files end up.
  const std::string& Final() const { return directory_; }
  // Throws RuntimeFailure naming the entry that cannot be moved; the
  // entries moved before it stay, the rest are removed with the staging
  // folder.
  void Commit();

 private:
  std::string directory_;
  std::string staging_;
  bool new_folder_ = false;
  bool committed_ = false;
};

// `message` with every staging folder of this process (StagedFolder::Dir)
// replaced by its final folder, so that a failure names the file the user
// asked for, not where it was being made.
std::string WithFinalPaths(std::string message);

}  // namespace gf
