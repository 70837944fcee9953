// Paths in configs: a config or hand file named inside a YAML resolves against that YAML's folder,
// one given with --set as typed (the current folder), an absent one is a shipped file; shipped
// files and hands are found without a checkout's current folder (tools/shipped_files.h).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "tests/expect_error.h"
#include "tools/config.h"
#include "tools/shipped_files.h"

namespace fs = std::filesystem;
using voxgrasp::tools::Config;

namespace {

fs::path write_yaml(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("voxgrasp_test_config_paths_" + std::to_string(::getpid())) / "sub";
  fs::create_directories(dir);
  std::ofstream(dir / name) << text;
  return dir / name;
}

TEST(ConfigPaths, RelativePathInAFileResolvesAgainstItsFolder) {
  const fs::path yaml = write_yaml("job.yaml", "hand: ../hands/h.yaml\nsim: /abs/sim.yaml\nout: runs/x.h5\n");
  Config c = Config::load(yaml.string());
  EXPECT_EQ(c.get_config_path("hand", "configs/hands/allegro.yaml"),
            (yaml.parent_path().parent_path() / "hands/h.yaml").string());
  EXPECT_EQ(c.get_config_path("sim", "configs/sim/simulator.yaml"), "/abs/sim.yaml");
  // Data and output keys stay relative to the current folder.
  EXPECT_EQ(c.get<std::string>("out", ""), "runs/x.h5");
  // What --print-config shows is the path in force.
  EXPECT_NE(c.dump_effective().find((yaml.parent_path().parent_path() / "hands/h.yaml").string()), std::string::npos);
}

TEST(ConfigPaths, OverrideResolvesAgainstTheCurrentFolder) {
  const fs::path yaml = write_yaml("job2.yaml", "hand: ../hands/h.yaml\nsimulator:\n  physics: p.yaml\n");
  Config c = Config::load(yaml.string(), {"hand=my/hand.yaml", "simulator={physics: q.yaml}"});
  EXPECT_EQ(c.get_config_path("hand", "configs/hands/allegro.yaml"), (fs::current_path() / "my/hand.yaml").string());
  EXPECT_EQ(c.get_config_path("simulator.physics", "configs/sim/physics.yaml"),
            (fs::current_path() / "q.yaml").string());
}

// The effective config names absolute paths: saved (--print-config, OUT/config.yaml) and read
// again from another folder, it names the same files.
TEST(ConfigPaths, TheEffectiveConfigReadElsewhereNamesTheSameFiles) {
  const fs::path yaml = write_yaml("job3.yaml", "hand: ../hands/h.yaml\n");
  Config c = Config::load(yaml.string(), {"sim=s.yaml"});
  const std::string hand = c.get_config_path("hand", "configs/hands/allegro.yaml");
  const std::string sim = c.get_config_path("sim", "configs/sim/simulator.yaml");
  const fs::path saved = yaml.parent_path() / "saved" / "config.yaml";
  fs::create_directories(saved.parent_path());
  std::ofstream(saved) << c.dump_effective();
  Config again = Config::load(saved.string());
  EXPECT_EQ(again.get_config_path("hand", "configs/hands/allegro.yaml"), hand);
  EXPECT_EQ(again.get_config_path("sim", "configs/sim/simulator.yaml"), sim);
  EXPECT_TRUE(fs::path(sim).is_absolute()) << sim;
}

TEST(ConfigPaths, AbsentKeyIsTheShippedFile) {
  Config c = Config::from_yaml_text("seed: 1\n");
  const std::string hand = c.get_config_path("hand", "configs/hands/allegro.yaml");
  EXPECT_TRUE(fs::path(hand).is_absolute()) << hand;
  EXPECT_TRUE(fs::equivalent(hand, fs::path(VOXGRASP_SOURCE_DIR) / "configs/hands/allegro.yaml")) << hand;
}

TEST(ShippedFiles, SearchesTheRootsInOrder) {
  const fs::path root = fs::temp_directory_path() / ("voxgrasp_test_shipped_root_" + std::to_string(::getpid()));
  fs::create_directories(root / "configs/hands");
  std::ofstream(root / "configs/hands/other.yaml") << "name: other_hand\nurdf: x.urdf\n";
  std::ofstream(root / "configs/only_here.yaml") << "a: 1\n";
  voxgrasp::tools::set_shipped_roots({root.string()});
  EXPECT_EQ(voxgrasp::tools::shipped_file("configs/only_here.yaml"), (root / "configs/only_here.yaml").string());
  // Not in the first root: the source tree.
  EXPECT_TRUE(fs::equivalent(voxgrasp::tools::shipped_file("configs/benchmark.yaml"),
                             fs::path(VOXGRASP_SOURCE_DIR) / "configs/benchmark.yaml"));
  EXPECT_EQ(voxgrasp::tools::shipped_hand("other_hand"), (root / "configs/hands/other.yaml").string());
  EXPECT_TRUE(fs::equivalent(voxgrasp::tools::shipped_hand("allegro_right"),
                             fs::path(VOXGRASP_SOURCE_DIR) / "configs/hands/allegro.yaml"));
  const std::string missing =
      voxgrasp::test::error_message_of([] { voxgrasp::tools::shipped_file("configs/no.yaml"); });
  EXPECT_NE(missing.find("shipped file configs/no.yaml not found (looked in " + root.string()), std::string::npos)
      << missing;
  const std::string hand = voxgrasp::test::error_message_of([] { voxgrasp::tools::shipped_hand("shadow"); });
  EXPECT_NE(hand.find("hand 'shadow' is not a shipped hand (shipped: other_hand, allegro_right)"), std::string::npos)
      << hand;
  voxgrasp::tools::set_shipped_roots({});
  fs::remove_all(root);
}

}  // namespace
