#pragma once
// File helpers: whole-file reads with clear errors, and atomic writes (temp file + rename,
// so a crash or a bad input never leaves a half-written output).

#include <string>

namespace auvplan {

/// The file's bytes; IoError naming the path when it cannot be read.
std::string read_text_file(const std::string& path);

/// Writes `content` to `path` atomically; IoError when it cannot.
void write_file_atomic(const std::string& path, const std::string& content);

}  // namespace auvplan
