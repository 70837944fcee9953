// `voxgrasp upgrade-h5`: converts HDF5 files of the older format (written by earlier voxgrasp
// versions) in place into the checksummed format this version reads (core/hdf5_upgrade.h), and
// grasp files of grasp vector version 1 into version 2 (data/datagen/grasp_vector_conversion.h;
// with the hand the file names, looked up among the shipped hands, or --hand).
//
//   voxgrasp upgrade-h5 [--no-backup] [--quiet] [--hand HAND.yaml] PATH...
//
// Each PATH is a file or a folder searched recursively for *.h5. An old-format NAME.h5 is written
// beside itself (NAME.h5.upgrade), the old file renamed to NAME.h5.old (unless --no-backup), then
// the new one renamed to NAME.h5. Files already in the new format are left alone. One line per
// file, then a summary; the exit status is non-zero when any file failed (after trying the rest).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>
#include <set>
#include <string>
#include <system_error>
#include <vector>

#include "core/error.h"
#include "core/hdf5_io.h"
#include "core/hdf5_upgrade.h"
#include "data/datagen/grasp_vector_conversion.h"
#include "data/io/grasp_dataset.h"
#include "tools/commands.h"
#include "tools/shipped_files.h"

namespace voxgrasp::tools {

namespace {

namespace fs = std::filesystem;

struct UpgradeArgs {
  std::vector<std::string> paths;
  std::string hand;  // hand YAML for grasp vector conversion; default: the shipped hand the file names
  bool no_backup = false;
  bool quiet = false;
};

struct Tally {
  int upgraded = 0, current = 0, skipped = 0, failed = 0;
};

// Renames `from` to `to`; throws naming both.
void rename_or_throw(const std::string& from, const std::string& to) {
  std::error_code ec;
  fs::rename(from, to, ec);
  VG_CHECK(!ec, "cannot rename '" << from << "' to '" << to << "' (" << ec.message() << ")");
}

// Moves `fresh` over `path`, keeping the old file as `backup` unless --no-backup.
void replace_with(const std::string& path, const std::string& fresh, const std::string& backup,
                  const UpgradeArgs& args) {
  if (args.no_backup) {
    rename_or_throw(fresh, path);  // replaces the old file in one step
    return;
  }
  rename_or_throw(path, backup);
  try {
    rename_or_throw(fresh, path);
  } catch (const Error&) {
    std::error_code ec;
    fs::rename(backup, path, ec);  // put the old file back
    throw;
  }
}

// A grasp file of grasp vector version 1 (in the current HDF5 format) rewritten as version 2;
// false when `path` is no such file.
bool upgrade_grasp_vector(const std::string& path, const UpgradeArgs& args) {
  if (!is_version_1_grasp_file(path)) return false;
  const GraspSetMeta meta = read_grasp_set_meta(path);
  const std::string hand_yaml =
      !args.hand.empty() ? args.hand : shipped_hand(meta.hand.empty() ? "allegro_right" : meta.hand);
  const auto hand = HandModel::load(hand_yaml);
  const std::string fresh = path + ".v2";
  const std::string backup = path + ".v1";
  VG_CHECK(args.no_backup || !fs::exists(backup),
           path << ": the backup name " << backup << " is taken; move it away or use --no-backup");
  const std::int64_t rows = convert_grasp_file_version(path, fresh, *hand);
  replace_with(path, fresh, backup, args);
  std::printf("%s: grasp vector version 1 -> 2 (%lld rows, hand %s)%s\n", path.c_str(), static_cast<long long>(rows),
              hand_yaml.c_str(), args.no_backup ? "" : ("; the version-1 file is " + backup).c_str());
  return true;
}

// Converts `path` in place; one line about it unless quiet and it was current.
void upgrade_in_place(const std::string& path, const UpgradeArgs& args, Tally* tally) {
  const std::string backup = path + ".old";
  const std::string fresh = path + ".upgrade";
  VG_CHECK(args.no_backup || !fs::exists(backup) || h5::File::try_open(path).valid(),
           path << ": the backup name " << backup << " is taken (an earlier upgrade's?); move it away or use "
                << "--no-backup");
  const h5::UpgradeResult r = h5::upgrade_file(path, fresh);
  if (r.already_current) {
    if (upgrade_grasp_vector(path, args)) {
      ++tally->upgraded;
      return;
    }
    ++tally->current;
    if (!args.quiet) std::printf("%s: already current\n", path.c_str());
    return;
  }
  replace_with(path, fresh, backup, args);
  ++tally->upgraded;
  upgrade_grasp_vector(path, args);
  std::printf("%s: upgraded (%lld datasets, %lld attributes)%s\n", path.c_str(), static_cast<long long>(r.datasets),
              static_cast<long long>(r.attributes), args.no_backup ? "" : ("; the old file is " + backup).c_str());
}

// The *.h5 files of `path` (itself when it is a file; a folder's recursively, sorted).
std::vector<std::string> h5_files(const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(path, ec);
  VG_CHECK(!ec && fs::exists(st), path << ": no such file or folder");
  if (!fs::is_directory(fs::status(path, ec))) return {path};
  std::vector<std::string> files;
  for (fs::recursive_directory_iterator it(path, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().extension() == ".h5" && (it->is_symlink() || it->is_regular_file()))
      files.push_back(it->path().string());
  }
  VG_CHECK(!ec, path << ": cannot list the folder (" << ec.message() << ")");
  std::sort(files.begin(), files.end());
  return files;
}

void run_upgrade_cmd(const UpgradeArgs& args) {
  Tally tally;
  std::set<std::string> seen;  // a file named twice (itself and its folder) is done once
  for (const auto& arg : args.paths) {
    std::vector<std::string> files;
    try {
      files = h5_files(arg);
    } catch (const Error& e) {
      ++tally.failed;
      std::printf("error: %s\n", e.what());
      continue;
    }
    for (const auto& file : files) {
      std::error_code ec;
      if (!seen.insert(fs::weakly_canonical(file, ec).string()).second) continue;
      if (fs::is_symlink(fs::symlink_status(file, ec))) {  // renaming would replace the link, not its target
        ++tally.skipped;
        std::printf("%s: skipped (a symbolic link; upgrade the file it points to)\n", file.c_str());
        continue;
      }
      try {
        upgrade_in_place(file, args, &tally);
      } catch (const std::exception& e) {
        ++tally.failed;
        std::printf("error: %s\n", e.what());
      }
    }
  }
  if (!args.quiet || tally.upgraded > 0 || tally.failed > 0 || tally.skipped > 0)
    std::printf("upgrade-h5: %d upgraded, %d already current, %d skipped, %d failed\n", tally.upgraded, tally.current,
                tally.skipped, tally.failed);
  std::fflush(stdout);
  VG_CHECK(tally.failed == 0, "upgrade-h5: " << tally.failed << " file(s) or path(s) failed (listed above)");
}

}  // namespace

void setup_upgrade_h5(CLI::App& app) {
  auto args = std::make_shared<UpgradeArgs>();
  auto* cmd = app.add_subcommand(
      "upgrade-h5", "Convert HDF5 files of earlier voxgrasp versions in place into the format this version reads");
  cmd->add_option("paths", args->paths, "Files, or folders searched recursively for *.h5")->required();
  cmd->add_option("--hand", args->hand,
                  "Hand YAML for converting grasp files of grasp vector version 1 (default: the shipped hand the "
                  "file names)");
  cmd->add_flag("--no-backup", args->no_backup, "Replace each old file instead of keeping it as NAME.h5.old");
  cmd->add_flag("--quiet,-q", args->quiet, "Print only the files upgraded or failed (and then the summary)");
  cmd->callback([args] { run_upgrade_cmd(*args); });
}

}  // namespace voxgrasp::tools
