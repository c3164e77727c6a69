#pragma once
// A regular file read in fixed-size chunks, for parsers that stream (the mission JSON
// reader): a 72 MB mission is never held in memory as one string.

#include <cstddef>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace auvplan {

class FileChunks {
 public:
  /// Whether `path` names a regular file (only those are streamed: a pipe or a device
  /// cannot be rewound, and read_text_file keeps its checks for them).
  static bool is_regular(const std::string& path);

  /// Opens `path` with read_text_file's errors: IoError when it cannot be opened or read,
  /// InputError ("file larger than 1024 MiB") past the same limit.
  explicit FileChunks(const std::string& path, std::size_t chunk_bytes = std::size_t{1} << 20);

  /// True when the file holds nothing but spaces, tabs and line breaks (reads ahead as far
  /// as needed, then starts again from the first byte).
  bool blank();

  /// A single-pass input iterator over the bytes (what nlohmann::json::sax_parse takes).
  class iterator {
   public:
    using iterator_category = std::input_iterator_tag;
    using value_type = char;
    using difference_type = std::ptrdiff_t;
    using pointer = const char*;
    using reference = const char&;

    iterator() = default;
    explicit iterator(FileChunks* file) : file_(file) {}
    reference operator*() const { return file_->buffer_[file_->pos_]; }
    iterator& operator++() {
      ++file_->pos_;
      return *this;
    }
    void operator++(int) { ++file_->pos_; }
    bool operator==(const iterator& other) const { return at_end() == other.at_end(); }

   private:
    bool at_end() const {
      return file_ == nullptr || (file_->pos_ == file_->size_ && !file_->refill());
    }
    FileChunks* file_ = nullptr;
  };

  iterator begin() { return iterator(this); }
  static iterator end() { return {}; }

 private:
  bool refill();  // the next chunk into buffer_; false at the end of the file
  void rewind();

  std::string path_;
  std::ifstream in_;
  std::vector<char> buffer_;
  std::size_t pos_ = 0;
  std::size_t size_ = 0;
  std::size_t total_ = 0;
};

}  // namespace auvplan
