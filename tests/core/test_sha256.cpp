// SHA-256 against the FIPS 180-4 / NIST example vectors, block-boundary lengths and files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/sha256.h"
#include "tests/expect_error.h"

namespace voxgrasp {
namespace {

TEST(Sha256, StandardVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, PointerAndStringAgreeAtBlockBoundaries) {
  // Lengths around the 55/56/64-byte padding edges hash the same either way, and differ.
  std::string previous;
  for (size_t n : {55, 56, 63, 64, 65, 119, 120, 128}) {
    const std::string s(n, 'x');
    const std::string h = sha256_hex(s.data(), s.size());
    EXPECT_EQ(h, sha256_hex(s)) << n;
    EXPECT_EQ(h.size(), 64u);
    EXPECT_NE(h, previous) << n;
    previous = h;
  }
}

TEST(Sha256, FileMatchesBytesAndMissingFileNamesThePath) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("voxgrasp_sha256_" + std::to_string(::getpid()))).string();
  std::string bytes;
  for (int i = 0; i < 200000; ++i) bytes.push_back(static_cast<char>(i * 31 % 251));  // > one read block
  std::ofstream(path, std::ios::binary) << bytes;
  EXPECT_EQ(sha256_file_hex(path), sha256_hex(bytes));
  std::filesystem::remove(path);
  test::expect_error([&] { sha256_file_hex(path); }, path);
  test::expect_error([] { sha256_file_hex(std::filesystem::temp_directory_path().string()); }, "reading");
}

}  // namespace
}  // namespace voxgrasp
