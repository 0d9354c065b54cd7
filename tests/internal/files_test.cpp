// The one file writer (internal/files.h), tested once here.
#include "internal/files.h"

#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <set>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "guidefield/core/error.h"
#include "test_util.h"

namespace gf {
namespace {
namespace fs = std::filesystem;

// The names in `directory`: a temporary file left behind would show here.
std::set<std::string> Names(const std::string& directory) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(directory)) names.insert(entry.path().filename().string());
  return names;
}

// The message of `write`, which must throw a RuntimeFailure naming `path`.
template <typename F>
std::string FailureOf(const std::string& path, F&& write) {
  return test::ErrorMessage<RuntimeFailure>(path + ": ", std::forward<F>(write));
}

TEST(WriteFileAtomically, WritesTheBytesAndNothingElse) {
  const std::string dir = test::ScratchDir();
  const std::string bytes = std::string("text\n\0\xff binary", 15);
  WriteFileAtomically(dir + "/out.bin", bytes);
  EXPECT_EQ(test::ReadFile(dir + "/out.bin"), bytes);
  EXPECT_EQ(Names(dir), std::set<std::string>{"out.bin"});
  WriteFileAtomically(dir + "/empty.txt", "");
  EXPECT_EQ(fs::file_size(dir + "/empty.txt"), 0u);
}

TEST(WriteFileAtomically, ReplacesAnExistingFile) {
  const std::string dir = test::ScratchDir();
  const std::string path = test::WriteFile(dir, "out.txt", "the old contents, longer than the new\n");
  WriteFileAtomically(path, "new\n");
  EXPECT_EQ(test::ReadFile(path), "new\n");
  EXPECT_EQ(Names(dir), std::set<std::string>{"out.txt"});
}

TEST(WriteFileAtomically, NewFileHasTheUsualPermissions) {
  // 0666 less the umask, as a file any other program creates (not the
  // 0600 of a mkstemp temporary file).
  const std::string dir = test::ScratchDir();
  const mode_t mask = ::umask(022);
  WriteFileAtomically(dir + "/out.txt", "x");
  ::umask(mask);
  struct stat status {};
  ASSERT_EQ(::stat((dir + "/out.txt").c_str(), &status), 0);
  EXPECT_EQ(status.st_mode & 0777, 0644u);
}

TEST(WriteFileAtomically, ParentIsAFileThrowsNamingThePath) {
  // Tests run as root, so a read-only folder would not stop them; a path
  // through a regular file cannot be created by anyone.
  const std::string dir = test::ScratchDir();
  test::WriteFile(dir, "plain", "a file, not a folder");
  const std::string path = dir + "/plain/out.txt";
  const std::string message = FailureOf(path, [&] { WriteFileAtomically(path, "x"); });
  EXPECT_EQ(message.rfind(path + ": cannot write (", 0), 0u) << message;
  EXPECT_EQ(Names(dir), std::set<std::string>{"plain"});
  EXPECT_EQ(test::ReadFile(dir + "/plain"), "a file, not a folder");
}

TEST(WriteFileAtomically, FailedRenameRemovesTheTemporaryFile) {
  // The temporary file is written; renaming it over a non-empty folder fails.
  const std::string dir = test::ScratchDir();
  fs::create_directories(dir + "/taken/inside");
  const std::string message = FailureOf(dir + "/taken", [&] { WriteFileAtomically(dir + "/taken", "x"); });
  EXPECT_EQ(message.rfind(dir + "/taken: cannot write (renaming into place: ", 0), 0u) << message;
  EXPECT_TRUE(fs::is_directory(dir + "/taken/inside"));
  EXPECT_EQ(Names(dir), std::set<std::string>{"taken"});
}

TEST(WriteFileAtomically, FailedWriteKeepsTheOldFile) {
  // A file size limit makes write() fail part way (EFBIG), as a full disk
  // would; root is bound by it too.
  const std::string dir = test::ScratchDir();
  const std::string path = test::WriteFile(dir, "out.txt", "old\n");
  struct rlimit saved {};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  struct rlimit limited = saved;
  limited.rlim_cur = 1024;
  const auto previous_handler = std::signal(SIGXFSZ, SIG_IGN);  // else the process is killed
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &limited), 0);
  const std::string message = FailureOf(path, [&] { WriteFileAtomically(path, std::string(64 * 1024, 'n')); });
  ::setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, previous_handler);
  EXPECT_EQ(message.rfind(path + ": cannot write (writing: ", 0), 0u) << message;
  EXPECT_EQ(test::ReadFile(path), "old\n");
  EXPECT_EQ(Names(dir), std::set<std::string>{"out.txt"});
}

TEST(WriteFileAtomically, EmptyPathThrows) {
  EXPECT_THROW(WriteFileAtomically("", "x"), RuntimeFailure);
}

TEST(MakeDirectories, CreatesParentsAndRefusesAFileInTheWay) {
  const std::string dir = test::ScratchDir();
  MakeDirectories(dir + "/a/b/c");
  EXPECT_TRUE(fs::is_directory(dir + "/a/b/c"));
  MakeDirectories(dir + "/a/b/c");  // already there: fine
  test::WriteFile(dir, "plain", "");
  const std::string message = FailureOf(dir + "/plain/sub", [&] { MakeDirectories(dir + "/plain/sub"); });
  EXPECT_EQ(message.rfind(dir + "/plain/sub: cannot create folder", 0), 0u) << message;
}

TEST(RequireRegularFile, RefusesWhatCannotBeReadToAnEnd) {
  const std::string dir = test::ScratchDir();
  const std::string file = test::WriteFile(dir, "a.txt", "x");
  EXPECT_NO_THROW(RequireRegularFile(file));
  EXPECT_EQ(ReadTextFile(file), "x");
  EXPECT_EQ(test::InputErrorMessage(dir + "/missing: ", [&] { RequireRegularFile(dir + "/missing"); }),
            dir + "/missing: missing file");
  const std::string fifo = dir + "/pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string not_regular = ": not a regular file (a folder, a device or a pipe)";
  EXPECT_EQ(test::InputErrorMessage(fifo, [&] { ReadTextFile(fifo); }), fifo + not_regular);  // would block
  EXPECT_EQ(test::InputErrorMessage(dir, [&] { ReadTextFile(dir); }), dir + not_regular);
  fs::create_symlink("/dev/zero", dir + "/zero");  // would never end
  EXPECT_EQ(test::InputErrorMessage(dir, [&] { ReadTextFile(dir + "/zero"); }), dir + "/zero" + not_regular);
  fs::create_symlink("loop", dir + "/loop");
  EXPECT_NE(test::InputErrorMessage(dir + "/loop: cannot open (", [&] { ReadTextFile(dir + "/loop"); }), "");
}

TEST(StagedFolder, ANewFolderAppearsWholeOnCommit) {
  const std::string dir = test::ScratchDir();
  const std::string out = dir + "/sub/out";
  {
    StagedFolder staged(out);
    EXPECT_FALSE(fs::exists(out));
    WriteFileAtomically(staged.Dir() + "/a.csv", "a");
    MakeDirectories(staged.Dir() + "/views");
    WriteFileAtomically(staged.Dir() + "/views/v.png", "v");
    EXPECT_FALSE(fs::exists(out));  // nothing shows before the commit
    staged.Commit();
  }
  EXPECT_EQ(Names(out), (std::set<std::string>{"a.csv", "views"}));
  EXPECT_EQ(test::ReadFile(out + "/views/v.png"), "v");
  EXPECT_EQ(Names(dir + "/sub"), std::set<std::string>{"out"});
}

TEST(StagedFolder, WithoutCommitNothingNewRemains) {
  const std::string dir = test::ScratchDir();
  try {
    StagedFolder staged(dir + "/out");
    WriteFileAtomically(staged.Dir() + "/a.csv", "a");
    throw InputError("a later step failed");
  } catch (const InputError&) {
  }
  EXPECT_EQ(Names(dir), std::set<std::string>{});
  // An existing folder keeps exactly what it held.
  const std::string used = dir + "/used";
  MakeDirectories(used);
  test::WriteFile(used, "a.csv", "old");
  {
    StagedFolder staged(used);
    WriteFileAtomically(staged.Dir() + "/a.csv", "new");
    WriteFileAtomically(staged.Dir() + "/b.csv", "new");
  }
  EXPECT_EQ(Names(used), std::set<std::string>{"a.csv"});
  EXPECT_EQ(test::ReadFile(used + "/a.csv"), "old");
}

TEST(StagedFolder, CommitIntoAnExistingFolderReplacesSameNamesKeepsTheRest) {
  const std::string dir = test::ScratchDir();
  test::WriteFile(dir, "a.csv", "old");
  test::WriteFile(dir, "notes.txt", "mine");
  MakeDirectories(dir + "/views");
  test::WriteFile(dir + "/views", "stale.png", "stale");
  StagedFolder staged(dir);
  WriteFileAtomically(staged.Dir() + "/a.csv", "new");
  MakeDirectories(staged.Dir() + "/views");
  WriteFileAtomically(staged.Dir() + "/views/v.png", "v");
  staged.Commit();
  EXPECT_EQ(Names(dir), (std::set<std::string>{"a.csv", "notes.txt", "views"}));
  EXPECT_EQ(test::ReadFile(dir + "/a.csv"), "new");
  EXPECT_EQ(test::ReadFile(dir + "/notes.txt"), "mine");
  EXPECT_EQ(Names(dir + "/views"), std::set<std::string>{"v.png"});  // a folder is replaced whole
}

TEST(StagedFolder, WhatAKilledRunLeftIsRemovedByTheNextRunIntoThePlace) {
  const std::string dir = test::ScratchDir();
  // A child that stages a file and dies without cleaning up, as under kill -9.
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    StagedFolder staged(dir + "/out");
    WriteFileAtomically(staged.Dir() + "/a.csv", "a");
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_EQ(Names(dir).size(), 1u);
  const std::string left = *Names(dir).begin();
  EXPECT_NE(left.find("out.partial-"), std::string::npos) << left;
  {
    StagedFolder next(dir + "/out");
    WriteFileAtomically(next.Dir() + "/b.csv", "b");
    next.Commit();
  }
  EXPECT_EQ(Names(dir), std::set<std::string>{"out"});
  EXPECT_EQ(Names(dir + "/out"), std::set<std::string>{"b.csv"});
}

TEST(StagedFolder, MessagesNameTheFinalFolder) {
  const std::string dir = test::ScratchDir();
  StagedFolder staged(dir + "/out");
  EXPECT_NE(staged.Dir(), staged.Final());
  EXPECT_EQ(WithFinalPaths(staged.Dir() + "/phi_t.gp: gnuplot failed; " + staged.Dir() + "/x"),
            dir + "/out/phi_t.gp: gnuplot failed; " + dir + "/out/x");
  EXPECT_EQ(WithFinalPaths("unrelated"), "unrelated");
  const std::string file = test::WriteFile(dir, "f", "x");
  EXPECT_NE(test::ErrorMessage<RuntimeFailure>(file + ": ", [&] { StagedFolder into_a_file(file); }), "");
}

}  // namespace
}  // namespace gf
