#include "auvplan/io/file_chunks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "auvplan/model/errors.hpp"

namespace auvplan {
namespace {

// The same limit and message as read_text_file (src/io/files.cpp).
constexpr std::size_t kMaxFileBytes = std::size_t{1} << 30;

[[noreturn]] void too_large(const std::string& path) {
  throw InputError(path, "", fmt::format("file larger than {} MiB", kMaxFileBytes >> 20));
}

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

}  // namespace

bool FileChunks::is_regular(const std::string& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}

FileChunks::FileChunks(const std::string& path, std::size_t chunk_bytes)
    : path_(path), buffer_(std::max<std::size_t>(chunk_bytes, 1)) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw IoError(path + ": is a directory, expected a file");
  }
  errno = 0;
  in_.open(path, std::ios::binary);
  if (!in_) {
    const int err = errno;
    throw IoError(path + ": cannot open for reading (" +
                  (err != 0 ? std::strerror(err) : "unknown reason") + ")");
  }
  const auto bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > kMaxFileBytes) too_large(path_);
}

bool FileChunks::refill() {
  pos_ = 0;
  size_ = 0;
  if (!in_) return false;
  in_.read(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
  size_ = static_cast<std::size_t>(in_.gcount());
  if (in_.bad()) throw IoError(path_ + ": read error");
  total_ += size_;
  if (total_ > kMaxFileBytes) too_large(path_);  // the file grew while being read
  return size_ > 0;
}

void FileChunks::rewind() {
  in_.clear();
  in_.seekg(0);
  if (!in_) throw IoError(path_ + ": read error");
  pos_ = 0;
  size_ = 0;
  total_ = 0;
}

bool FileChunks::blank() {
  rewind();
  bool first = true;
  while (refill()) {
    const auto* begin = buffer_.data();
    if (std::find_if_not(begin, begin + size_, is_blank) != begin + size_) {
      if (first) return false;  // the first chunk is still in the buffer
      rewind();
      return false;
    }
    first = false;
  }
  rewind();
  return true;
}

}  // namespace auvplan
