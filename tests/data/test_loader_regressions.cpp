// Files that the fuzz harnesses (tests/fuzz, scripts/fuzz.sh) found to crash a loader, kept under
// tests/data/fuzz/: each must now give one voxgrasp::Error naming the file and what is wrong.
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "data/hand/hand_model.h"
#include "data/io/grasp_dataset.h"
#include "data/render/depth_image.h"
#include "data/render/mesh_file.h"
#include "tests/expect_error.h"

using namespace voxgrasp;

namespace {

std::string fuzz_input(const std::string& name) {
  return std::string(VOXGRASP_SOURCE_DIR) + "/tests/data/fuzz/" + name;
}

// fuzz_grasps: a grasps.h5 whose `object_names` claims 553,648,130 strings in 31 KB; reading its
// attributes allocated 4.4 GB first (out of memory). It is in HDF5's old format, without metadata
// checksums, which the layer now refuses before HDF5 parses anything (core/hdf5_format.h); the
// shape check that first caught it is Hdf5Io.ShapesThatTheFileCannotHoldAreRejected.
TEST(LoaderRegressions, GraspSetWhoseNamesClaimHalfABillionStrings) {
  const std::string path = fuzz_input("grasps_claims_553648130_names.h5");
  for (const auto& read : {std::function<void()>([&] { read_grasp_set_meta(path); }),
                           std::function<void()>([&] { read_grasp_set(path); })}) {
    const std::string msg = test::error_message_of(read);
    EXPECT_NE(msg.find(path + ": written without metadata checksums (HDF5 superblock version 0)"), std::string::npos)
        << msg;
  }
}

// fuzz_depth: a 337-byte TIFF whose header claims more pixels than OpenCV's limit; imread threw
// cv::Exception past read_depth, which ended the program (std::terminate under the harness).
TEST(LoaderRegressions, DepthImageClaimingTooManyPixels) {
  const std::string path = fuzz_input("depth_claims_too_many_pixels.tiff");
  const std::string msg = test::error_message_of([&] { read_depth(path); });
  EXPECT_NE(msg.find("read_depth: cannot read image '" + path + "' (OpenCV: "), std::string::npos) << msg;
}

// fuzz_mesh: an OBJ whose second group has a face naming vertex 9 of 3. assimp 5.2 refuses it and
// leaks the group's half-built mesh (its own allocation, suppressed in scripts/lsan.supp); the
// refusal must reach the caller as one error naming the file.
TEST(LoaderRegressions, ObjGroupWithFaceIndexOutOfRange) {
  const std::string path = fuzz_input("obj_group_face_index_out_of_range.obj");
  const std::string msg = test::error_message_of([&] { load_mesh(path); });
  EXPECT_NE(msg.find("load_mesh: cannot read mesh '" + path + "': "), std::string::npos) << msg;
}

// fuzz_hand: the hand description (URDF + hand YAML). A small two-finger hand, then each damage
// the harness found or checks for: every one must be one voxgrasp::Error naming what is wrong.
const std::string kPinchUrdf = R"(<robot name="pinch">
  <link name="palm"><collision><geometry><box size="0.02 0.08 0.08"/></geometry></collision></link>
  <link name="a1"><collision><origin xyz="0 0 0.02"/><geometry><sphere radius="0.01"/></geometry></collision></link>
  <link name="b1"><collision><origin xyz="0 0 0.02"/><geometry><box size="0.01 0.01 0.04"/></geometry></collision></link>
  <joint name="ja" type="revolute"><parent link="palm"/><child link="a1"/><origin xyz="0.01 0.03 0.04"/>
    <axis xyz="0 1 0"/><limit lower="-0.5" upper="1.5" effort="0.7" velocity="1"/></joint>
  <joint name="jb" type="revolute"><parent link="palm"/><child link="b1"/><origin xyz="0.01 -0.03 0.04"/>
    <axis xyz="0 -1 0"/><limit lower="-0.5" upper="1.5" effort="0.7" velocity="1"/></joint>
</robot>)";
const std::string kPinchYaml = R"(name: pinch
palm: {link: palm, normal: [1, 0, 0], fingers: [0, 0, 1], thumb: [0, 1, 0], center: [0.01, 0, 0]}
preshape:
  - {name: a, joint: ja, lower: -0.2, upper: 0.5}
fingers:
  - {name: a, joints: [ja], closing: {ja: 1.0}}
  - {name: b, joints: [jb], closing: {jb: 0.5}}
)";

// `text` with its first `from` replaced by `to` (which must be there).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

TEST(LoaderRegressions, HandYamlWithWrongTypesOrNonFiniteNumbers) {
  ASSERT_NO_THROW(HandModel::from_strings(kPinchUrdf, kPinchYaml, "pinch"));
  const std::vector<std::pair<std::string, std::string>> yaml_damage = {
      // The harness's first finding: a closing speed yaml-cpp cannot convert escaped as
      // YAML::TypedBadConversion<double>.
      {replaced(kPinchYaml, "{ja: 1.0}", "{ja: fast}"), "closing speed of 'ja'' has the wrong type"},
      {replaced(kPinchYaml, "joints: [ja]", "joints: [{x: 1}]"), "'fingers[].joints[]' has the wrong type"},
      {replaced(kPinchYaml, "closing: {ja: 1.0}", "closing: {[ja]: 1.0}"), "closing of finger 'a'' has the wrong type"},
      {replaced(kPinchYaml, "name: pinch", "name: [pinch]"), "key 'name' has the wrong type"},
      // A closing joint of a finger not read yet: std::out_of_range from a map lookup escaped.
      {replaced(kPinchYaml, "closing: {ja: 1.0}", "closing: {ja: 1.0, jb: 1.0}"),
       "closing joint 'jb' is not among finger 'a''s joints"},
      {replaced(kPinchYaml, "- {name: b, joints: [jb], closing: {jb: 0.5}}", "- 3"), "hand YAML pinch: "},
      {replaced(kPinchYaml, "{ja: 1.0}", "{ja: .inf}"), "closing speed of 'ja'' must be finite"},
      {replaced(kPinchYaml, "lower: -0.2", "lower: .nan"), "'preshape[].lower' must be finite"},
      {replaced(kPinchYaml, "normal: [1, 0, 0]", "normal: [0, 0, 0]"), "'palm.normal' must not be zero"},
      {replaced(kPinchYaml, "center: [0.01, 0, 0]", "center: [.inf, 0, 0]"), "'palm.center' must be finite"},
  };
  // Each (URDF, hand YAML) must give an error holding `expected`.
  const auto expect_refused = [](const std::string& urdf, const std::string& yaml, const std::string& expected) {
    const std::string msg = test::error_message_of([&] { HandModel::from_strings(urdf, yaml, "pinch"); });
    EXPECT_NE(msg.find(expected), std::string::npos) << "expected '" << expected << "' in: " << msg;
  };
  for (const auto& [yaml, expected] : yaml_damage) expect_refused(kPinchUrdf, yaml, expected);
  const std::vector<std::pair<std::string, std::string>> urdf_damage = {
      // urdfdom itself refuses non-finite numbers (its own message is printed above ours).
      {replaced(kPinchUrdf, "<origin xyz=\"0.01 0.03 0.04\"/>", "<origin xyz=\"nan 0.03 0.04\"/>"),
       "hand URDF of pinch: does not parse"},
      {replaced(kPinchUrdf, "radius=\"0.01\"", "radius=\"-0.01\""), "link 'a1' has a sphere of radius -0.01"},
      {replaced(kPinchUrdf, "size=\"0.01 0.01 0.04\"", "size=\"0.01 -1 0.04\""), "link 'b1' has a box of size"},
      {replaced(kPinchUrdf, "effort=\"0.7\"", "effort=\"-1\""), "effort >= 0"},
  };
  for (const auto& [urdf, expected] : urdf_damage) expect_refused(urdf, kPinchYaml, expected);
}

}  // namespace
