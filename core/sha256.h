// SHA-256 (FIPS 180-4) of bytes in memory or of a file, as 64 lower-case hex digits. Used to name
// cache files after their inputs (mesh files, generated-object descriptions).
#pragma once

#include <cstddef>
#include <string>

namespace voxgrasp {

// Digest of `size` bytes at `data` ("e3b0c442...b855" for no bytes).
std::string sha256_hex(const void* data, size_t size);
std::string sha256_hex(const std::string& bytes);
// Digest of a file's bytes, read in blocks. Throws voxgrasp::Error naming the path when it cannot
// be opened or read.
std::string sha256_file_hex(const std::string& path);

}  // namespace voxgrasp
