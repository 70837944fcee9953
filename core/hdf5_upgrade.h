// Converting a file of HDF5's older format (superblock version 0 or 1, variable-length strings, as
// voxgrasp wrote before hdf5_format.h) into the checksummed format the layer reads. The old file
// is parsed by HDF5 without checksums: convert only files you trust (your own runs).
//
//   h5::UpgradeResult r = h5::upgrade_file("run/grasps.h5", "run/grasps.h5.new");
//
// Root-level datasets and the attributes of the file and of each dataset are copied through the
// layer (hdf5_io.h), element values bit for bit:
//   - extendible datasets [N, row...] (first dimension unlimited) with the source's dtype, row
//     shape, chunk rows, deflate level and shuffle, copied a few chunks at a time;
//   - fixed-shape numeric datasets (scalars included), read and written whole;
//   - 1-D string datasets (variable or fixed length) as fixed-length UTF-8 string lists;
//   - scalar attributes: strings (fixed-length ASCII stays ASCII, others become UTF-8), integers
//     (int32 when they fit 32 bits in the source type, else int64), floats (as double).
// Anything else (groups, links other than hard ones, compound or other element types, array
// attributes, filters other than deflate and shuffle) is refused with one voxgrasp::Error naming
// the file and the object.
#pragma once

#include <cstdint>
#include <string>

namespace voxgrasp::h5 {

struct UpgradeResult {
  // True when `in` was already in the checksummed format (nothing written).
  bool already_current = false;
  std::int64_t datasets = 0;    // datasets copied
  std::int64_t attributes = 0;  // attributes copied (of the file and of the datasets)
};

// Writes the contents of the old-format file `in` to `out` in the checksummed format: first to
// `out + ".part"`, renamed to `out` once written, flushed and reopened by File::open. On failure
// `.part` is removed and `out` left as it was. Throws voxgrasp::Error naming `in` (no such file,
// not an HDF5 file, an object it cannot copy, a failed read or write).
UpgradeResult upgrade_file(const std::string& in, const std::string& out);

}  // namespace voxgrasp::h5
