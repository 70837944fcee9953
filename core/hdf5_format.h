// The HDF5 file format this layer writes, and the checks that let it read only that format.
//
// HDF5 1.10 parses whatever a file's bytes say, and a corrupt file can crash it or make it
// allocate without bound (docs/reliability.md, "Fuzzing": overflows in H5HG_read and
// H5VM_memcpyvv, terabyte allocations). Its newer format guards every piece of metadata with a
// checksum that the library verifies before using it. voxgrasp writes only that format:
//   - superblock version 2 (checksummed; version 3 would refuse to reopen a file whose writer was
//     killed until h5clear ran, and datagen and train resume such files);
//   - every object header version 2 ("OHDR", checksummed), links and attributes in those headers
//     or in checksummed heaps and B-trees, chunk indexes of the 1.10 format (checksummed);
//   - every chunk of every non-empty dataset filtered with Fletcher-32, so data is checked too;
//   - fixed-length strings only (variable-length ones live in the global heap, which has no
//     checksum).
// Before HDF5 sees a file, check_file_format reads the superblock's first bytes itself; after
// H5Fopen, check_object_headers checks the first bytes of every object header the links name,
// because HDF5 falls back to the unchecksummed version-1 header when the "OHDR" signature is
// missing. Files of other formats (an older voxgrasp, another program) are refused with a
// message saying so.
#pragma once

#include <cstdint>
#include <string>

namespace voxgrasp::h5 {

// How check_file_format's answer starts for a file in HDF5's older format (superblock version 0
// or 1, as earlier voxgrasp versions wrote): such a file can be converted (hdf5_upgrade.h).
extern const char kOldFormatProblem[];

// "" when the file at `path` starts with the HDF5 signature and a version 2 or 3 superblock with
// 8-byte addresses and lengths, whose root object header is a version 2 header inside the file;
// otherwise what is wrong, worded to follow "path: " ("not an HDF5 file", "written without ...").
std::string check_file_format(const std::string& path);

// "" when every object reachable by hard links from the root group of the open file `file`
// (an hid_t) has a version 2 header inside the file and no link is external or user-defined;
// otherwise what is wrong (naming the link), worded as above (a header "without a checksum",
// "an external ... link").
std::string check_object_headers(std::int64_t file, const std::string& path);

}  // namespace voxgrasp::h5
