// read_text_file / write_file_atomic: limits, links, modes and no clobbering.

#include "auvplan/io/files.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>

#include "auvplan/model/errors.hpp"

namespace auvplan {
namespace {

namespace fs = std::filesystem;

class Scratch {
 public:
  Scratch() {
    static std::atomic<int> counter{0};
    dir_ = fs::temp_directory_path() /
           ("auvplan-files-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path operator/(const std::string& name) const { return dir_ / name; }
  std::size_t entries() const {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++n;
    return n;
  }

 private:
  fs::path dir_;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

mode_t mode_of(const fs::path& p) {
  struct stat st {};
  EXPECT_EQ(::stat(p.c_str(), &st), 0) << p;
  return st.st_mode & 07777;
}

TEST(WriteFileAtomic, ReplacesTheContentAndLeavesNoTemporary) {
  const Scratch s;
  write_file_atomic((s / "out.json").string(), "one");
  write_file_atomic((s / "out.json").string(), "two");
  EXPECT_EQ(slurp(s / "out.json"), "two");
  EXPECT_EQ(s.entries(), 1U);
}

TEST(WriteFileAtomic, AReplacedFileKeepsItsMode) {
  const Scratch s;
  const fs::path out = s / "secret.json";
  write_file_atomic(out.string(), "old");
  ASSERT_EQ(::chmod(out.c_str(), 0600), 0);
  write_file_atomic(out.string(), "new");
  EXPECT_EQ(mode_of(out), 0600U);
  EXPECT_EQ(slurp(out), "new");
}

TEST(WriteFileAtomic, ANewFileGetsTheUmasksMode) {
  const Scratch s;
  const mode_t mask = ::umask(022);
  write_file_atomic((s / "new.json").string(), "x");
  ::umask(mask);
  EXPECT_EQ(mode_of(s / "new.json"), 0644U);  // not mkstemp's 0600
}

// The temporary's name was `<out>.tmp.<pid>`: a link planted there redirected the write.
TEST(WriteFileAtomic, ALinkPlantedAtTheOldTemporaryNameIsNotFollowed) {
  const Scratch s;
  const fs::path victim = s / "victim.txt";
  { std::ofstream(victim) << "precious"; }
  const fs::path out = s / "route.json";
  fs::create_symlink(victim, out.string() + ".tmp." + std::to_string(::getpid()));
  write_file_atomic(out.string(), "route");
  EXPECT_EQ(slurp(victim), "precious");
  EXPECT_EQ(slurp(out), "route");
}

TEST(WriteFileAtomic, ALinkIsFollowedAndStaysEvenWhenDangling) {
  const Scratch s;
  const fs::path target = s / "real.json";
  const fs::path link = s / "link.json";
  fs::create_symlink("real.json", link);  // relative, dangling: real.json does not exist yet
  write_file_atomic(link.string(), "first");
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(link)));
  EXPECT_EQ(slurp(target), "first");
  write_file_atomic(link.string(), "second");
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(link)));
  EXPECT_EQ(slurp(target), "second");
}

TEST(WriteFileAtomic, ALinkLoopAndADirectoryAreIoErrors) {
  const Scratch s;
  fs::create_symlink("b", s / "a");
  fs::create_symlink("a", s / "b");
  EXPECT_THROW(write_file_atomic((s / "a").string(), "x"), IoError);
  fs::create_directory(s / "dir");
  EXPECT_THROW(write_file_atomic((s / "dir").string(), "x"), IoError);
}

TEST(ReadTextFile, ARegularFileOverTheLimitIsRefusedBeforeItIsRead) {
  const Scratch s;
  const fs::path big = s / "big.oplib";
  { std::ofstream(big) << "x"; }
  fs::resize_file(big, std::uintmax_t{1} << 31);  // sparse: 2 GiB declared, nothing written
  try {
    (void)read_text_file(big.string());
    FAIL() << "a 2 GiB file was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("1024 MiB"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)read_text_file((s / "big.oplib").string(), 16), InputError);
}

TEST(ReadTextFile, AFifoWithoutAWriterReadsAsEmptyAtOnce) {
  const Scratch s;
  const fs::path fifo = s / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(read_text_file(fifo.string()), "");  // before: blocked in open() forever
}

TEST(ReadTextFile, MissingFilesAndDirectoriesAreIoErrors) {
  const Scratch s;
  EXPECT_THROW((void)read_text_file((s / "none").string()), IoError);
  fs::create_directory(s / "d");
  EXPECT_THROW((void)read_text_file((s / "d").string()), IoError);
}

}  // namespace
}  // namespace auvplan
