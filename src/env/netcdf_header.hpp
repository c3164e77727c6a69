#pragma once
// A structural check of a classic-format NetCDF header (CDF-1, CDF-2 "64-bit offset",
// CDF-5 "64-bit data"), made before nc_open. libnetcdf sizes its allocations from the
// header's counts and lengths before it compares them with the file, so a few KB of
// crafted header make it ask for gigabytes, and when such an allocation fails its clean-up
// dereferences NULL (tests/data/fuzz-findings/README.md). The walk here refuses every
// declared count or length that the rest of the file cannot hold or that is above the
// limits below (docs/environment.md, "Classic NetCDF headers are checked"); it allocates nothing
// that a count or length sizes. NetCDF-4 (HDF5) files, and anything else that is not classic, are
// left to the library.

#include <cstddef>
#include <string>

namespace auvplan::netcdf_header {

/// The limits a classic header is held to. libnetcdf's own NC_MAX_* constants, which it
/// no longer enforces (netcdf.h: "not enforced after 4.5.0").
inline constexpr std::size_t kMaxDims = 1024;      ///< NC_MAX_DIMS: dimensions in the file
inline constexpr std::size_t kMaxAttrs = 8192;     ///< NC_MAX_ATTRS: attributes per list
inline constexpr std::size_t kMaxVars = 8192;      ///< NC_MAX_VARS: variables in the file
inline constexpr std::size_t kMaxVarDims = 1024;   ///< NC_MAX_VAR_DIMS: dimensions per variable
inline constexpr std::size_t kMaxNameBytes = 256;  ///< NC_MAX_NAME: bytes of a name
/// Bytes of one attribute's values (a long "history" is a few KB; 16 MiB leaves room).
inline constexpr std::size_t kMaxAttributeBytes = std::size_t{16} << 20;

/// Walks `file`'s header when it starts with a classic magic ("CDF" 1, 2 or 5) and throws
/// an InputError naming `source`, `json_path`, the file, the header field and the limit
/// (or the bytes left in the file) at the first value out of bounds. Returns without a
/// word for a file that is not classic or cannot be opened: nc_open reports those.
void check(const std::string& file, const std::string& source, const std::string& json_path);

}  // namespace auvplan::netcdf_header
