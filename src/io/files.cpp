#include "auvplan/io/files.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "auvplan/model/errors.hpp"

namespace auvplan {
namespace {

// No input auvplan reads comes near this (a complete 5000-waypoint mission is ~1 GB of
// JSON only in pathological formatting); it stops /dev/zero or a wrong path from eating
// all memory before any parser sees a byte.
constexpr std::size_t kMaxFileBytes = std::size_t{1} << 30;

// Writes to a target that is not a regular file (/dev/null, /dev/stdout, a FIFO) in place:
// renaming a temporary over it would replace the device or pipe with a plain file.
void write_in_place(const std::string& path, const std::string& content) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw IoError(path + ": cannot open for writing (" + std::strerror(errno) + ")");
  out << content;
  out.flush();
  if (!out) throw IoError(path + ": write failed (" + std::strerror(errno) + ")");
}

}  // namespace

std::string read_text_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw IoError(path + ": is a directory, expected a file");
  }
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw IoError(path + ": cannot open for reading (" +
                  (err != 0 ? std::strerror(err) : "unknown reason") + ")");
  }
  // Read in chunks rather than by file size: pipes and /dev/* report no useful size.
  std::string out;
  std::string chunk(std::size_t{1} << 20, '\0');
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    if (out.size() + got > kMaxFileBytes) {
      throw InputError(path, "", fmt::format("file larger than {} MiB", kMaxFileBytes >> 20));
    }
    out.append(chunk.data(), got);
  }
  if (in.bad()) throw IoError(path + ": read error");
  return out;
}

void write_file_atomic(const std::string& path, const std::string& content) {
  namespace fs = std::filesystem;
  std::error_code ec;
  // A symbolic link is followed: the file it names is replaced, the link stays.
  std::string target = path;
  if (fs::is_symlink(fs::symlink_status(path, ec))) {
    const fs::path resolved = fs::weakly_canonical(fs::path(path), ec);
    if (ec) throw IoError(path + ": cannot resolve the link (" + ec.message() + ")");
    target = resolved.string();
  }
  const fs::file_status st = fs::status(target, ec);
  if (fs::exists(st) && !fs::is_regular_file(st)) {
    if (fs::is_directory(st)) throw IoError(path + ": is a directory");
    write_in_place(target, content);
    return;
  }
  // The temporary lives beside the target so that the rename stays on one filesystem.
  const std::string tmp = target + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      throw IoError(path + ": cannot open for writing (" + std::strerror(errno) + ")");
    }
    out << content;
    out.flush();
    if (!out) {
      out.close();
      std::remove(tmp.c_str());
      throw IoError(path + ": write failed");
    }
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw IoError(path + ": cannot replace (" + ec.message() + ")");
  }
}

}  // namespace auvplan
