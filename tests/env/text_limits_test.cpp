// The load pipeline's size limit for OPLib/TSPLIB and Tsiligirides text: a file beyond it is
// refused from its first bytes, never read whole. The big files are sparse (a hole after a
// short start), so the tests write a few bytes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "auvplan/load/load.hpp"
#include "auvplan/model/errors.hpp"
#include "env/env_fixtures.hpp"

namespace auvplan {
namespace {

// `head`, then a hole up to `size` bytes (it reads as zero bytes).
std::string sparse_file(const test::TempDir& dir, const std::string& name, const std::string& head,
                        std::uintmax_t size) {
  const std::string path = dir.file(name);
  std::ofstream(path, std::ios::binary) << head;
  std::filesystem::resize_file(path, size);
  return path;
}

std::string load_error(const std::string& path) {
  try {
    load_problem(path);
  } catch (const InputError& e) {
    return e.what();
  } catch (const IoError& e) {
    return std::string("IoError: ") + e.what();
  }
  return "";
}

constexpr std::uintmax_t kGiB = std::uintmax_t{1} << 30;

TEST(TextLimits, AGibibyteOplibFileIsRefusedBeforeItIsRead) {
  // It was read whole (8-9 s, 1 GB) before the OPLib reader saw its first line.
  test::TempDir dir("oplib_gib");
  const std::string path =
      sparse_file(dir, "big.oplib", "NAME : big\nTYPE : OP\nDIMENSION : 3\n", kGiB);
  const std::string message = load_error(path);
  EXPECT_NE(message.find("big.oplib"), std::string::npos) << message;
  EXPECT_NE(message.find("an OPLib/TSPLIB file of 1073741824 bytes"), std::string::npos) << message;
  EXPECT_NE(message.find("limit of 64 MiB"), std::string::npos) << message;
}

TEST(TextLimits, ATextFileIsDetectedFromItsFirstBytes) {
  test::TempDir dir("txt");
  const std::string tsil = sparse_file(dir, "big.txt", "100 1\n0 0 0\n", kMaxTextProblemBytes + 1);
  const std::string message = load_error(tsil);
  EXPECT_NE(message.find("a Tsiligirides file"), std::string::npos) << message;
  EXPECT_NE(message.find("limit of 64 MiB"), std::string::npos) << message;
  // An OPLib header without the extension.
  const std::string op = sparse_file(dir, "big.dat", "NAME : x\n", kGiB);
  EXPECT_NE(load_error(op).find("an OPLib/TSPLIB file"), std::string::npos);
}

TEST(TextLimits, JsonInAFileOfAnotherNameKeepsTheStreamingPath) {
  // No text-format limit for JSON: the mission reader streams it and stops at the first
  // bad byte (the hole's NULs), whatever the size.
  test::TempDir dir("json");
  const std::string path = sparse_file(dir, "big.txt", "{\"format\": ", 2 * kMaxTextProblemBytes);
  const std::string message = load_error(path);
  EXPECT_EQ(message.find("limit of"), std::string::npos) << message;
  EXPECT_NE(message.find("big.txt"), std::string::npos) << message;
}

TEST(TextLimits, TextAtTheLimitIsStillParsed) {
  test::TempDir dir("small");
  const std::string path = dir.file("ok.txt");
  std::ofstream(path) << "100 1\n0 0 0\n10 0 0\n5 5 3\n";
  EXPECT_EQ(load_problem(path).size(), 3U);
  // The same limit on text already in memory (a request body), before parsing.
  const std::string big(kMaxTextProblemBytes + 1, ' ');
  try {
    load_problem_text("NAME : x\n" + big, "<body>");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("limit of 64 MiB"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace auvplan
