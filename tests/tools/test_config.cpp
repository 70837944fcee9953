// tools/config: strict YAML reading, overrides, unknown keys and wrong types named.
#include <gtest/gtest.h>

#include "tests/expect_error.h"
#include "tools/config.h"

using voxgrasp::Error;
using voxgrasp::tools::Config;

namespace {

TEST(Config, ReadsValuesAndDefaults) {
  Config c = Config::from_yaml_text("a: 3\nb:\n  c: 0.5\n  d: [1, 2]\nname: box\n");
  EXPECT_EQ(c.get<int>("a", 0), 3);
  EXPECT_DOUBLE_EQ(c.get<double>("b.c", 0.0), 0.5);
  EXPECT_EQ(c.get<std::vector<int>>("b.d", {}), (std::vector<int>{1, 2}));
  EXPECT_EQ(c.get<std::string>("name", ""), "box");
  EXPECT_EQ(c.get<int>("missing", 7), 7);
  EXPECT_NO_THROW(c.check_all_used());
}

TEST(Config, OverridesReplaceAndCreateKeys) {
  Config c = Config::from_yaml_text("optimizer:\n  lr: 0.001\n");
  c.apply_override("optimizer.lr=1e-4");
  c.apply_override("optimizer.momentum=0.9");
  EXPECT_DOUBLE_EQ(c.get<double>("optimizer.lr", 0), 1e-4);
  EXPECT_DOUBLE_EQ(c.get<double>("optimizer.momentum", 0), 0.9);
  EXPECT_NE(voxgrasp::test::error_message_of([&] { c.apply_override("no-equals-sign"); }).find("KEY=VALUE"),
            std::string::npos);
}

TEST(Config, UnknownKeyIsNamed) {
  Config c = Config::from_yaml_text("optimizer:\n  lr: 0.001\n  lrr: 0.1\n", "config x.yaml");
  c.get<double>("optimizer.lr", 0);
  std::string msg = voxgrasp::test::error_message_of([&] { c.check_all_used(); });
  EXPECT_NE(msg.find("'optimizer.lrr'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("x.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("lr"), std::string::npos) << msg;
}

TEST(Config, WrongTypeIsNamed) {
  Config c = Config::from_yaml_text("epochs: ten\n");
  std::string msg = voxgrasp::test::error_message_of([&] { c.get<int>("epochs", 1); });
  EXPECT_NE(msg.find("'epochs'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("integer"), std::string::npos) << msg;
}

TEST(Config, MissingRequiredKeyAndFile) {
  Config c = Config::from_yaml_text("a: 1\n");
  EXPECT_NE(voxgrasp::test::error_message_of([&] { c.require<std::string>("data.path"); }).find("'data.path'"),
            std::string::npos);
  EXPECT_NE(voxgrasp::test::error_message_of([] { Config::load("/no/such/file.yaml"); }).find("/no/such/file.yaml"),
            std::string::npos);
}

TEST(Config, EffectiveConfigIncludesDefaults) {
  Config c = Config::from_yaml_text("a: 2\n");
  c.get<int>("a", 0);
  c.get<double>("b.c", 0.25);
  std::string text = c.dump_effective();
  Config back = Config::from_yaml_text(text);
  EXPECT_EQ(back.get<int>("a", 0), 2);
  EXPECT_DOUBLE_EQ(back.get<double>("b.c", 0), 0.25);
}

// Found by fuzz_config (tests/fuzz): a key that is a list or a map ("? [x, y]") made the unknown-key
// check throw yaml-cpp's "bad conversion", which named neither the file nor the key.
TEST(Config, KeyThatIsAListOrMapIsOneClearError) {
  std::string msg =
      voxgrasp::test::error_message_of([] { Config::from_yaml_text("a:\n  ? [x, y]\n  : 1\n", "config k.yaml"); });
  EXPECT_NE(msg.find("k.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line 2 is a list"), std::string::npos) << msg;
  Config c = Config::from_yaml_text("a: 1\n", "config k.yaml");
  msg = voxgrasp::test::error_message_of([&] { c.apply_override("b={{x: 1}: 2}"); });
  EXPECT_NE(msg.find("--set b"), std::string::npos) << msg;
  EXPECT_NE(msg.find("is a map"), std::string::npos) << msg;
}

// Found by fuzz_config: nine lines of aliases, each map repeating the one before ten times, stand
// for 10^9 keys, and the unknown-key check walked them all (a hang). Such a tree is rejected on
// reading, in the file and through --set.
TEST(Config, AliasesThatExpandToBillionsOfKeysAreRejected) {
  std::string text = "l0: &l0 {a: 1, b: 1, c: 1, d: 1, e: 1, f: 1, g: 1, h: 1, i: 1, j: 1}\n";
  for (int k = 1; k < 9; ++k) {
    const std::string prev = "*l" + std::to_string(k - 1);
    text += "l" + std::to_string(k) + ": &l" + std::to_string(k) + " {";
    for (char key = 'a'; key <= 'j'; ++key) text += std::string(key == 'a' ? "" : ", ") + key + ": " + prev;
    text += "}\n";
  }
  std::string msg = voxgrasp::test::error_message_of([&] { Config::from_yaml_text(text, "config laughs.yaml"); });
  EXPECT_NE(msg.find("laughs.yaml: more than 100000 values once its aliases"), std::string::npos) << msg;
  Config c;
  msg = voxgrasp::test::error_message_of([&] { c.apply_override("big=" + text); });
  EXPECT_NE(msg.find("more than 100000 values"), std::string::npos) << msg;
  // Aliases of a config's size are fine.
  Config small = Config::from_yaml_text("a: &a {x: 1, y: 2}\nb: *a\n");
  EXPECT_EQ(small.get<int>("b.y", 0), 2);
  small.get<int>("a.x", 0);
  small.get<int>("a.y", 0);
  small.get<int>("b.x", 0);
  EXPECT_NO_THROW(small.check_all_used());
}

}  // namespace
