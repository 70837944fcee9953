// Shards of a datagen job; see shards.h.
#include "data/datagen/shards.h"

#include <cstdlib>
#include <sstream>

#include "core/error.h"

namespace voxgrasp {

std::string Shard::problem() const {
  std::ostringstream os;
  if (count < 0) os << "shard " << str() << ": count must be >= 1";
  else if (count > 0 && (index < 0 || index >= count))
    os << "shard " << str() << ": index must be in [0, " << count << ")";
  return os.str();
}

std::string Shard::str() const { return std::to_string(index) + "/" + std::to_string(count); }

namespace {

// A whole non-negative decimal number, or -1.
long long parse_count(const std::string& s) {
  if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos) return -1;
  return std::strtoll(s.c_str(), nullptr, 10);
}

}  // namespace

Shard parse_shard(const std::string& text) {
  const size_t slash = text.find('/');
  const long long i = slash == std::string::npos ? -1 : parse_count(text.substr(0, slash));
  const long long n = slash == std::string::npos ? -1 : parse_count(text.substr(slash + 1));
  VG_CHECK(i >= 0 && n >= 1 && i < n, "--shard '" << text << "': expected I/N with 0 <= I < N, e.g. 0/4");
  return Shard{static_cast<int>(i), static_cast<int>(n)};
}

ItemRange shard_items(std::int64_t total, const Shard& s) {
  VG_CHECK(s.problem().empty(), s.problem());
  if (!s.sharded()) return {0, total};
  return {total * s.index / s.count, total * (s.index + 1) / s.count};
}

std::string shard_path(const std::string& out, const Shard& s) {
  if (!s.sharded()) return out;
  return out + ".shard-" + std::to_string(s.index) + "-of-" + std::to_string(s.count) + ".h5";
}

}  // namespace voxgrasp
