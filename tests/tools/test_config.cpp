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

}  // namespace
