// The classic-header check made before nc_open (src/env/netcdf_header.cpp): hand-built
// headers with counts and lengths the file cannot hold or above the limits are refused with
// a message naming the file, the field and the limit; valid files of every classic version
// pass; the fuzzers' reproducers (tests/data/fuzz-findings) give an InputError, also when
// memory is short (libnetcdf itself crashed on one of them then).
#include "env/netcdf_header.hpp"

#include <gtest/gtest.h>
#include <netcdf.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "auvplan/env/grid.hpp"
#include "auvplan/model/errors.hpp"
#include "support/child_process.hpp"

namespace auvplan {
namespace {

namespace fs = std::filesystem;

// A classic header byte by byte: NON_NEG fields are 4 bytes (CDF-1, CDF-2) or 8 (CDF-5),
// OFFSET fields 4 (CDF-1) or 8.
struct Bytes {
  int version = 1;
  std::string s;

  explicit Bytes(int v) : version(v) { s = std::string("CDF") + static_cast<char>(v); }
  Bytes& be(std::uint64_t x, int n) {
    for (int k = n - 1; k >= 0; --k) s += static_cast<char>((x >> (8 * k)) & 0xFF);
    return *this;
  }
  Bytes& u32(std::uint64_t x) { return be(x, 4); }
  Bytes& nonneg(std::uint64_t x) { return be(x, version == 5 ? 8 : 4); }
  Bytes& offset(std::uint64_t x) { return be(x, version == 1 ? 4 : 8); }
  Bytes& name(const std::string& n) {
    nonneg(n.size());
    s += n;
    while (s.size() % 4 != 0) s += '\0';
    return *this;
  }
  Bytes& zeros(std::size_t n) {
    s.append(n, '\0');
    return *this;
  }
};

// numrecs, two dimensions lat(2) and lon(3), a global text attribute, one float variable
// uo(lat, lon) with a double attribute: the shape of a small currents file.
Bytes valid_header(int version) {
  Bytes b(version);
  b.nonneg(0);
  b.u32(0x0A).nonneg(2).name("lat").nonneg(2).name("lon").nonneg(3);
  b.u32(0x0C).nonneg(1).name("title").u32(2).nonneg(5);
  b.s += "casco";
  b.zeros(3);
  b.u32(0x0B).nonneg(1).name("uo").nonneg(2).nonneg(0).nonneg(1);
  b.u32(0x0C).nonneg(1).name("scale_factor").u32(6).nonneg(1).be(0x3FF0000000000000, 8);
  b.u32(5).nonneg(24).offset(b.s.size() + (version == 1 ? 4 : 8));
  return b;
}

class NetcdfHeader : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("auvplan-netcdf-header-" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& bytes, const std::string& name = "h.nc") const {
    const std::string file = (dir_ / name).string();
    std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
    return file;
  }
  // The check's message for `bytes`, or "" when it accepts them.
  std::string refusal(const std::string& bytes) const {
    const std::string file = write(bytes);
    try {
      netcdf_header::check(file, "m.json", "$.currents");
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("m.json"), std::string::npos) << what;
      EXPECT_NE(what.find("\"" + file + "\""), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
      return what;
    }
    return "";
  }

  fs::path dir_;
};

TEST_F(NetcdfHeader, HandBuiltValidHeadersOfEveryVersionPass) {
  for (const int v : {1, 2, 5}) {
    Bytes b = valid_header(v);
    b.zeros(24);
    EXPECT_EQ(refusal(b.s), "") << "CDF-" << v;
  }
}

TEST_F(NetcdfHeader, FilesWrittenByLibnetcdfPassAndStillLoad) {
  for (const int mode : {0, NC_64BIT_OFFSET, NC_64BIT_DATA}) {
    const std::string file = (dir_ / ("lib" + std::to_string(mode) + ".nc")).string();
    int id = -1;
    ASSERT_EQ(nc_create(file.c_str(), NC_CLOBBER | mode, &id), NC_NOERR);
    int dt = -1;
    int di = -1;
    int dj = -1;
    ASSERT_EQ(nc_def_dim(id, "time", NC_UNLIMITED, &dt), NC_NOERR);
    ASSERT_EQ(nc_def_dim(id, "lat", 2, &di), NC_NOERR);
    ASSERT_EQ(nc_def_dim(id, "lon", 3, &dj), NC_NOERR);
    int vi = -1;
    int vj = -1;
    int vu = -1;
    ASSERT_EQ(nc_def_var(id, "lat", NC_DOUBLE, 1, &di, &vi), NC_NOERR);
    ASSERT_EQ(nc_def_var(id, "lon", NC_DOUBLE, 1, &dj, &vj), NC_NOERR);
    const int dims[] = {dt, di, dj};
    ASSERT_EQ(nc_def_var(id, "uo", NC_SHORT, 3, dims, &vu), NC_NOERR);
    const std::string history(5000, 'h');
    ASSERT_EQ(nc_put_att_text(id, NC_GLOBAL, "history", history.size(), history.c_str()), NC_NOERR);
    const double scale = 0.5;
    ASSERT_EQ(nc_put_att_double(id, vu, "scale_factor", NC_DOUBLE, 1, &scale), NC_NOERR);
    const short fill = -999;
    ASSERT_EQ(nc_put_att_short(id, vu, "_FillValue", NC_SHORT, 1, &fill), NC_NOERR);
    ASSERT_EQ(nc_put_att_text(id, vi, "units", 13, "degrees_north"), NC_NOERR);
    ASSERT_EQ(nc_put_att_text(id, vj, "units", 12, "degrees_east"), NC_NOERR);
    ASSERT_EQ(nc_enddef(id), NC_NOERR);
    const double lat[] = {43.0, 43.1};
    const double lon[] = {-70.3, -70.2, -70.1};
    ASSERT_EQ(nc_put_var_double(id, vi, lat), NC_NOERR);
    ASSERT_EQ(nc_put_var_double(id, vj, lon), NC_NOERR);
    const std::size_t start[] = {0, 0, 0};
    const std::size_t count[] = {1, 2, 3};
    const short u[] = {1, 2, 3, 4, 5, 6};
    ASSERT_EQ(nc_put_vara_short(id, vu, start, count, u), NC_NOERR);
    ASSERT_EQ(nc_close(id), NC_NOERR);

    EXPECT_NO_THROW(netcdf_header::check(file, "m.json", "$.currents")) << mode;
    const GeoGrid g = read_netcdf_grid(file, "uo", "m.json", "$.currents");
    ASSERT_EQ(g.values.size(), 6u) << mode;
    EXPECT_DOUBLE_EQ(g.values[5], 3.0) << mode;
  }
}

// Empty lists (ABSENT: a zero tag and a zero count of the version's width) as libnetcdf
// writes them: no global attributes, a variable without attributes, no variables at all.
TEST_F(NetcdfHeader, EmptyListsWrittenByLibnetcdfPass) {
  for (const int mode : {0, NC_64BIT_OFFSET, NC_64BIT_DATA}) {
    for (const bool with_var : {false, true}) {
      const std::string file =
          (dir_ / ("empty" + std::to_string(mode) + std::to_string(with_var) + ".nc")).string();
      int id = -1;
      ASSERT_EQ(nc_create(file.c_str(), NC_CLOBBER | mode, &id), NC_NOERR);
      int d = -1;
      ASSERT_EQ(nc_def_dim(id, "x", 4, &d), NC_NOERR);
      int v = -1;
      if (with_var) {
        ASSERT_EQ(nc_def_var(id, "mask", NC_BYTE, 1, &d, &v), NC_NOERR);
      }
      ASSERT_EQ(nc_close(id), NC_NOERR);
      EXPECT_NO_THROW(netcdf_header::check(file, "m.json", "$.currents")) << mode << with_var;
      // The same header with its last byte cut is refused: the walk reached its end.
      std::ifstream in(file, std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)), {});
      const std::size_t header = with_var ? bytes.size() - 4 : bytes.size();
      EXPECT_NE(refusal(bytes.substr(0, header - 1)), "") << mode << with_var;
    }
  }
}

TEST_F(NetcdfHeader, EveryTruncationInsideTheHeaderIsRefused) {
  for (const int v : {1, 2, 5}) {
    const std::string full = valid_header(v).s;
    for (std::size_t cut = 4; cut < full.size(); ++cut) {
      const std::string why = refusal(full.substr(0, cut));
      EXPECT_NE(why.find("classic header"), std::string::npos) << "CDF-" << v << " cut at " << cut;
    }
  }
}

TEST_F(NetcdfHeader, CountsTheFileCannotHoldAreRefusedBeforeTheLimit) {
  Bytes b(1);
  b.nonneg(0).u32(0x0A).nonneg(0x01010101).zeros(6000);
  const std::string why = refusal(b.s);
  EXPECT_NE(why.find("dim_list count 16843009 needs at least 8 bytes each, more than the 6000 "
                     "bytes left in the file (of 6016)"),
            std::string::npos)
      << why;
}

TEST_F(NetcdfHeader, CountsAboveTheLimitsAreRefusedEvenWhenTheFileHoldsThem) {
  Bytes dims(1);
  dims.nonneg(0).u32(0x0A).nonneg(1025).zeros(1025 * 8);
  EXPECT_NE(refusal(dims.s).find("dim_list count 1025 is more than the limit of 1024 "
                                 "(NC_MAX_DIMS"),
            std::string::npos);

  Bytes atts(1);
  atts.nonneg(0).u32(0).nonneg(0).u32(0x0C).nonneg(8193).zeros(8193 * 12);
  EXPECT_NE(refusal(atts.s).find("gatt_list count 8193 is more than the limit of 8192 "
                                 "(NC_MAX_ATTRS"),
            std::string::npos);

  Bytes rank(1);
  rank.nonneg(0).u32(0x0A).nonneg(1).name("x").nonneg(1).u32(0).nonneg(0);
  rank.u32(0x0B).nonneg(1).name("v").nonneg(1025).zeros(1025 * 4 + 64);
  EXPECT_NE(refusal(rank.s).find("var_list[0].dimids count 1025 is more than the limit of "
                                 "1024 (NC_MAX_VAR_DIMS"),
            std::string::npos);
}

TEST_F(NetcdfHeader, HugeAndOverlongNamesAreRefused) {
  Bytes huge(1);
  huge.nonneg(0).u32(0x0A).nonneg(1).nonneg(0xFFFFFFFF).zeros(64);
  EXPECT_NE(refusal(huge.s).find("dim_list[0].name length 4294967295 is more than the 64 "
                                 "bytes left in the file"),
            std::string::npos);

  Bytes overlong(1);
  overlong.nonneg(0).u32(0x0A).nonneg(1).name(std::string(257, 'n')).nonneg(2);
  EXPECT_NE(refusal(overlong.s)
                .find("dim_list[0].name length 257 is more than the limit of "
                      "256 bytes (NC_MAX_NAME"),
            std::string::npos);
}

TEST_F(NetcdfHeader, SixtyFourBitCountsAndValueSizesDoNotWrap) {
  // CDF-5: 2^62 doubles is 2^65 bytes, which wraps to 0 in 64 bits.
  Bytes values(5);
  values.nonneg(0).u32(0).nonneg(0).u32(0x0C).nonneg(1).name("a").u32(6);
  values.nonneg(std::uint64_t{1} << 62).zeros(16);
  EXPECT_NE(refusal(values.s).find("gatt_list[0].values: 4611686018427387904 values of 8 "
                                   "bytes are more than the 16 bytes left"),
            std::string::npos);

  Bytes count(5);
  count.nonneg(0).u32(0x0A).nonneg(std::uint64_t{1} << 63).zeros(16);
  EXPECT_NE(refusal(count.s).find("dim_list count 9223372036854775808 needs at least 16 bytes "
                                  "each"),
            std::string::npos);

  // CDF-2's 8-byte begin: the valid header less its last 4 bytes ends inside it.
  const std::string cdf2 = valid_header(2).s;
  EXPECT_NE(refusal(cdf2.substr(0, cdf2.size() - 4)).find("ends inside var_list[0].begin"),
            std::string::npos);
  // Types 7..11 exist in CDF-5 only.
  Bytes ubyte(1);
  ubyte.nonneg(0).u32(0).nonneg(0).u32(0x0C).nonneg(1).name("a").u32(7).nonneg(1).zeros(4);
  EXPECT_NE(refusal(ubyte.s).find("gatt_list[0].nc_type 7 is not a type of the CDF-1 format"),
            std::string::npos);
}

TEST_F(NetcdfHeader, DimensionIdsOutsideTheDimListAreRefused) {
  Bytes b(1);
  b.nonneg(0).u32(0x0A).nonneg(1).name("x").nonneg(2);
  b.u32(0).nonneg(0);
  b.u32(0x0B).nonneg(1).name("v").nonneg(1).nonneg(1).u32(0).nonneg(0).u32(5).nonneg(8).offset(0);
  EXPECT_NE(refusal(b.s).find("var_list[0].dimids[0] is 1, but the file has 1 dimensions"),
            std::string::npos);
}

TEST_F(NetcdfHeader, NonClassicFilesAreLeftToTheLibrary) {
  EXPECT_EQ(refusal(std::string("\x89HDF\r\n\x1a\n") + std::string(64, '\xff')), "");
  EXPECT_EQ(refusal(std::string("CDF\x03") + std::string(64, '\xff')), "");
  EXPECT_EQ(refusal("CD"), "");
}

const char* const kFindings[] = {"netcdf-classic-header-huge-alloc.nc",
                                 "netcdf-classic-header-segv-low-memory.nc",
                                 "netcdf-classic-name-length-oom.nc"};

std::string finding(const char* name) {
  return std::string(AUVPLAN_TEST_DATA) + "/fuzz-findings/" + name;
}

TEST(NetcdfHeaderFindings, EachReproducerIsAnInputErrorNamingAHeaderField) {
  for (const char* name : kFindings) {
    try {
      read_netcdf_grid(finding(name), "uo", "m.json", "$.currents");
      ADD_FAILURE() << name << " was read";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("classic header: "), std::string::npos)
          << name << ": " << e.what();
    }
  }
}

// The process's address space now, in bytes (the first field of /proc/self/statm).
std::uint64_t address_space_bytes() {
  std::ifstream statm("/proc/self/statm");
  std::uint64_t pages = 0;
  statm >> pages;
  return pages * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
}

TEST(NetcdfHeaderFindings, UnderAMemoryLimitEachReproducerExitsCleanlyNotOnASignal) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "ASan reserves terabytes of address space: RLIMIT_AS cannot be applied";
#endif
  for (const char* name : kFindings) {
    const std::string file = finding(name);
    std::fflush(nullptr);
    const auto child = test::run_in_child([&]() -> std::string {
      // 400 MB above what the child uses now: libnetcdf's failing allocation came at ~900 MB.
      const rlim_t cap = address_space_bytes() + (rlim_t{400} << 20);
      const rlimit lim{cap, cap};
      if (setrlimit(RLIMIT_AS, &lim) != 0) return "setrlimit failed";
      try {
        read_netcdf_grid(file, "uo", "m.json", "$.currents");
        return "read";
      } catch (const InputError&) {
        return "InputError";
      }
    });
    ASSERT_EQ(child.signal, 0) << name << ": signal " << child.signal;
    EXPECT_EQ(child.output, "InputError") << name;
  }
}

}  // namespace
}  // namespace auvplan
