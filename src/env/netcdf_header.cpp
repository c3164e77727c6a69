#include "netcdf_header.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <memory>

#include "auvplan/model/errors.hpp"

// The layout walked here is the classic format specification (NetCDF User Guide, "File
// Format Specification"):
//   header    = magic numrecs dim_list gatt_list var_list
//   dim_list  = ABSENT | NC_DIMENSION nelems [dim ...]        dim  = name dim_length
//   att_list  = ABSENT | NC_ATTRIBUTE nelems [attr ...]       attr = name nc_type nelems values
//   var_list  = ABSENT | NC_VARIABLE nelems [var ...]
//   var       = name nelems [dimid ...] vatt_list nc_type vsize begin
//   name      = nelems bytes, padded to 4; values padded to 4
// Tags and nc_type are 4 bytes; every other count, length and size (NON_NEG) is 4 bytes in
// CDF-1 and CDF-2 and 8 in CDF-5; begin (OFFSET) is 4 bytes in CDF-1 and 8 in CDF-2 and
// CDF-5. All big-endian. ABSENT is a zero tag and a zero count.

namespace auvplan::netcdf_header {
namespace {

constexpr std::uint32_t kTagDimension = 0x0A;
constexpr std::uint32_t kTagVariable = 0x0B;
constexpr std::uint32_t kTagAttribute = 0x0C;

struct FileCloser {
  void operator()(std::FILE* f) const noexcept { std::fclose(f); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

// Bytes of one value of an nc_type (0: not a type of this version).
std::uint64_t type_size(std::uint32_t type, int version) {
  switch (type) {
    case 1:  // NC_BYTE
    case 2:  // NC_CHAR
      return 1;
    case 3:  // NC_SHORT
      return 2;
    case 4:  // NC_INT
    case 5:  // NC_FLOAT
      return 4;
    case 6:  // NC_DOUBLE
      return 8;
    default:
      break;
  }
  if (version != 5) return 0;
  switch (type) {
    case 7:  // NC_UBYTE
      return 1;
    case 8:  // NC_USHORT
      return 2;
    case 9:  // NC_UINT
      return 4;
    case 10:  // NC_INT64
    case 11:  // NC_UINT64
      return 8;
    default:
      return 0;
  }
}

// n rounded up to a multiple of 4; n is at most the file's size, so this cannot wrap.
std::uint64_t pad4(std::uint64_t n) { return (n + 3) & ~std::uint64_t{3}; }

class Walker {
 public:
  Walker(std::FILE* f, std::uint64_t size, int version, const std::string& file,
         const std::string& source, const std::string& json_path)
      : f_(f),
        size_(size),
        version_(version),
        nonneg_(version == 5 ? 8 : 4),
        offset_(version == 1 ? 4 : 8),
        file_(file),
        source_(source),
        json_path_(json_path) {}

  void header() {
    pos_ = 4;  // the magic
    number(nonneg_, "numrecs");
    const std::uint64_t ndims = dim_list();
    att_list("gatt_list");
    var_list(ndims);
  }

 private:
  std::uint64_t left() const { return size_ - pos_; }

  [[noreturn]] void fail(const std::string& problem) const {
    throw InputError(source_, json_path_,
                     fmt::format("NetCDF file \"{}\": classic header: {}", file_, problem));
  }

  // A big-endian number of `bytes` (4 or 8) bytes.
  std::uint64_t number(unsigned bytes, const std::string& field) {
    unsigned char b[8];
    if (left() < bytes || std::fread(b, 1, bytes, f_) != bytes) {
      fail(fmt::format("the file ends inside {} (the file has {} bytes)", field, size_));
    }
    pos_ += bytes;
    std::uint64_t v = 0;
    for (unsigned k = 0; k < bytes; ++k) v = (v << 8) | b[k];
    return v;
  }

  void skip(std::uint64_t bytes, const std::string& field) {
    if (bytes > left()) {
      fail(fmt::format("{} needs {} bytes, more than the {} bytes left in the file (of {})", field,
                       bytes, left(), size_));
    }
    if (::fseeko(f_, static_cast<off_t>(pos_ + bytes), SEEK_SET) != 0) {
      fail(fmt::format("cannot seek past {}", field));
    }
    pos_ += bytes;
  }

  // A count of elements of at least `min_bytes` each: the file must hold them all, and
  // there may be at most `limit` (`limit_name` says which).
  void check_count(std::uint64_t n, std::uint64_t min_bytes, std::uint64_t limit,
                   const char* limit_name, const std::string& field) const {
    if (n > left() / min_bytes) {
      fail(fmt::format(
          "{} count {} needs at least {} bytes each, more than the {} bytes left in the "
          "file (of {})",
          field, n, min_bytes, left(), size_));
    }
    if (n > limit) {
      fail(fmt::format("{} count {} is more than the limit of {} ({}, docs/environment.md)", field,
                       n, limit, limit_name));
    }
  }

  void name(const std::string& field) {
    const std::uint64_t len = number(nonneg_, field + " length");
    if (len > left()) {
      fail(fmt::format("{} length {} is more than the {} bytes left in the file (of {})", field,
                       len, left(), size_));
    }
    if (len > kMaxNameBytes) {
      fail(
          fmt::format("{} length {} is more than the limit of {} bytes (NC_MAX_NAME, "
                      "docs/environment.md)",
                      field, len, kMaxNameBytes));
    }
    skip(pad4(len), field);
  }

  // The list's tag and count; a zero tag (ABSENT) must come with a zero count.
  std::uint64_t list_head(std::uint32_t tag, const std::string& field) {
    const std::uint64_t t = number(4, field + " tag");
    const std::uint64_t n = number(nonneg_, field + " count");
    if (t == 0 && n == 0) return 0;
    if (t != tag) {
      fail(fmt::format("{} tag is {}, not {} (or 0 for an empty list)", field, t, tag));
    }
    return n;
  }

  std::uint64_t dim_list() {
    const std::uint64_t n = list_head(kTagDimension, "dim_list");
    check_count(n, 2 * nonneg_, kMaxDims, "NC_MAX_DIMS", "dim_list");
    for (std::uint64_t d = 0; d < n; ++d) {
      const std::string field = fmt::format("dim_list[{}]", d);
      name(field + ".name");
      number(nonneg_, field + ".length");
    }
    return n;
  }

  void att_list(const std::string& list) {
    const std::uint64_t n = list_head(kTagAttribute, list);
    check_count(n, 2 * nonneg_ + 4, kMaxAttrs, "NC_MAX_ATTRS", list);
    for (std::uint64_t a = 0; a < n; ++a) {
      const std::string field = fmt::format("{}[{}]", list, a);
      name(field + ".name");
      const std::uint64_t tsize = type(field + ".nc_type");
      const std::uint64_t count = number(nonneg_, field + ".nelems");
      if (count > left() / tsize) {
        fail(fmt::format(
            "{}.values: {} values of {} bytes are more than the {} bytes left in the file "
            "(of {})",
            field, count, tsize, left(), size_));
      }
      const std::uint64_t bytes = count * tsize;
      if (bytes > kMaxAttributeBytes) {
        fail(
            fmt::format("{}.values take {} bytes, more than the limit of {} bytes "
                        "(docs/environment.md)",
                        field, bytes, kMaxAttributeBytes));
      }
      skip(pad4(bytes), field + ".values");
    }
  }

  std::uint64_t type(const std::string& field) {
    const std::uint64_t t = number(4, field);
    const std::uint64_t s = t <= 11 ? type_size(static_cast<std::uint32_t>(t), version_) : 0;
    if (s == 0) fail(fmt::format("{} {} is not a type of the CDF-{} format", field, t, version_));
    return s;
  }

  void var_list(std::uint64_t ndims) {
    const std::uint64_t n = list_head(kTagVariable, "var_list");
    // name length, dimension count, an empty vatt_list, nc_type, vsize, begin
    check_count(n, nonneg_ + nonneg_ + (4 + nonneg_) + 4 + nonneg_ + offset_, kMaxVars,
                "NC_MAX_VARS", "var_list");
    for (std::uint64_t v = 0; v < n; ++v) {
      const std::string field = fmt::format("var_list[{}]", v);
      name(field + ".name");
      const std::uint64_t rank = number(nonneg_, field + ".dimids");
      check_count(rank, nonneg_, kMaxVarDims, "NC_MAX_VAR_DIMS", field + ".dimids");
      for (std::uint64_t d = 0; d < rank; ++d) {
        const std::uint64_t id = number(nonneg_, fmt::format("{}.dimids[{}]", field, d));
        if (id >= ndims) {
          fail(fmt::format("{}.dimids[{}] is {}, but the file has {} dimensions", field, d, id,
                           ndims));
        }
      }
      att_list(field + ".vatt_list");
      type(field + ".nc_type");
      number(nonneg_, field + ".vsize");
      number(offset_, field + ".begin");
    }
  }

  std::FILE* f_;
  std::uint64_t size_;
  std::uint64_t pos_ = 0;
  int version_;
  unsigned nonneg_;
  unsigned offset_;
  const std::string& file_;
  const std::string& source_;
  const std::string& json_path_;
};

}  // namespace

void check(const std::string& file, const std::string& source, const std::string& json_path) {
  // O_NONBLOCK: a FIFO or device is not waited on here (only regular files are walked).
  const int fd = ::open(file.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return;
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return;
  }
  FilePtr f(::fdopen(fd, "rb"));
  if (!f) {
    ::close(fd);
    return;
  }
  unsigned char magic[4];
  if (std::fread(magic, 1, 4, f.get()) != 4) return;
  if (magic[0] != 'C' || magic[1] != 'D' || magic[2] != 'F') return;
  if (magic[3] != 1 && magic[3] != 2 && magic[3] != 5) return;
  Walker(f.get(), static_cast<std::uint64_t>(st.st_size), magic[3], file, source, json_path)
      .header();
}

}  // namespace auvplan::netcdf_header
