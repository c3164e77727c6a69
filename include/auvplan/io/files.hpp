#pragma once
// File helpers: whole-file reads with clear errors and a size limit, and atomic writes
// (an exclusive temporary file beside the target, fsync, rename), so that a crash or a bad
// input never leaves a half-written or clobbered output.

#include <cstddef>
#include <string>

namespace auvplan {

/// The largest input file auvplan reads by default (1 GiB): it stops /dev/zero or a wrong
/// path from eating all memory before any parser sees a byte.
inline constexpr std::size_t kMaxInputBytes = std::size_t{1} << 30;

/// The file's bytes. A regular file larger than `max_bytes` is refused before it is read
/// (InputError naming the path and the limit); a pipe or FIFO is read up to the limit and
/// gives up after 30 s without data (IoError), so a FIFO without a writer never hangs.
/// IoError naming the path when it cannot be read.
std::string read_text_file(const std::string& path, std::size_t max_bytes = kMaxInputBytes);

/// Writes `content` to `path` atomically: a temporary created exclusively (mkstemp) in the
/// target's folder, fsync'd, then renamed over the target, and the folder fsync'd. A
/// replaced file keeps its mode (and its owner when the process may set it); a new file
/// gets 0666 & ~umask. A symbolic link is followed, even a dangling one: the file it names
/// is written and the link stays. A target that is not a regular file (/dev/null, a FIFO
/// with a reader) is written in place. IoError when it cannot.
void write_file_atomic(const std::string& path, const std::string& content);

}  // namespace auvplan
