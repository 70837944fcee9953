// The unknown-key check of every config reader (see config_keys.h).
#include "core/config_keys.h"

#include <sstream>

#include "core/error.h"

namespace voxgrasp {
namespace {

// " (<label>: k1, k2)", or "" without a label or keys.
std::string known_list(const std::string& label, const std::vector<std::string>& known) {
  if (label.empty() || known.empty()) return "";
  std::ostringstream os;
  os << " (" << label << ": ";
  for (size_t i = 0; i < known.size(); ++i) os << (i ? ", " : "") << known[i];
  os << ")";
  return os.str();
}

}  // namespace

void throw_unknown_keys(const std::string& where, const std::vector<std::string>& unknown,
                        const std::string& known_label, const std::vector<std::string>& known) {
  std::ostringstream os;
  os << where << ": unknown key" << (unknown.size() > 1 ? "s" : "") << " ";
  for (size_t i = 0; i < unknown.size(); ++i) os << (i ? ", " : "") << "'" << unknown[i] << "'";
  os << known_list(known_label, known);
  throw Error(os.str());
}

void check_known_keys(const std::vector<std::string>& given, const std::set<std::string>& known,
                      const std::string& where, const std::string& known_label, KeyNaming naming) {
  for (const std::string& key : given) {
    if (known.count(key)) continue;
    const std::vector<std::string> names(known.begin(), known.end());
    if (naming == KeyNaming::kPath) VG_FAIL(where << key << ": unknown key" << known_list(known_label, names));
    throw_unknown_keys(where, {key}, known_label, names);
  }
}

}  // namespace voxgrasp
