// Names of an enum's values in one table that serves both directions, so the name a config file
// gives and the name the program prints cannot drift apart:
//
//   constexpr EnumName<PlaneMethod> kPlaneMethodNames[] = {{PlaneMethod::kRansac, "ransac"},
//                                                          {PlaneMethod::kPcl, "pcl"}};
//   enum_name(PlaneMethod::kPcl, kPlaneMethodNames)                                → "pcl"
//   enum_from_name("lmeds", kPlaneMethodNames, "perception: unknown plane method")
//     throws Error "perception: unknown plane method 'lmeds' (expected ransac or pcl)"
//
// A value may have several names (aliases); enum_name gives the first one listed.
#pragma once

#include <cstddef>
#include <string>

#include "core/error.h"

namespace voxgrasp {

template <typename E>
struct EnumName {
  E value;
  const char* name;
};

// "a", "a or b", "a, b or c".
template <typename E, std::size_t N>
std::string enum_names_list(const EnumName<E> (&names)[N]) {
  std::string list;
  for (std::size_t i = 0; i < N; ++i) {
    if (i > 0) list += i + 1 == N ? " or " : ", ";
    list += names[i].name;
  }
  return list;
}

// The first name of `value`, or "?" for a value the table lacks.
template <typename E, std::size_t N>
const char* enum_name(E value, const EnumName<E> (&names)[N]) {
  for (const EnumName<E>& n : names)
    if (n.value == value) return n.name;
  return "?";
}

// The value named `name`; otherwise throws "<what> '<name>' (expected <the names>)".
template <typename E, std::size_t N>
E enum_from_name(const std::string& name, const EnumName<E> (&names)[N], const char* what) {
  for (const EnumName<E>& n : names)
    if (name == n.name) return n.value;
  VG_FAIL(what << " '" << name << "' (expected " << enum_names_list(names) << ")");
}

}  // namespace voxgrasp
