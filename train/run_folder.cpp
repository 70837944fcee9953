#include "train/run_folder.h"

#include <cstdio>
#include <ctime>
#include <filesystem>

#include "core/error.h"

namespace voxgrasp {

namespace fs = std::filesystem;

RunFolder::RunFolder(const std::string& out, const std::string& kind, bool writer)
    : out_(out), dir_(out + "/" + kind), kind_(kind), writer_(writer) {
  VG_CHECK(!out.empty(), "run folder: the output folder (out / --out) is empty");
  if (!writer) return;
  std::error_code ec;
  fs::create_directories(dir_ + "/checkpoints", ec);
  VG_CHECK(!ec, "run folder: cannot create " << dir_ << "/checkpoints (" << ec.message() << ")");
}

bool RunFolder::has_checkpoint() const { return fs::exists(last_checkpoint()); }

void RunFolder::write_text_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    VG_CHECK(f, "cannot write " << tmp);
    f << text;
    f.flush();
    VG_CHECK(f.good(), "write to " << tmp << " failed");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  VG_CHECK(!ec, "cannot rename " << tmp << " to " << path << " (" << ec.message() << ")");
}

void RunFolder::log(const std::string& message, bool echo) {
  if (!writer_) return;
  if (!log_.is_open()) log_.open(file("log.txt"), std::ios::app);
  std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  if (log_) {
    log_ << stamp << " " << message << "\n";
    log_.flush();
  }
  if (echo) std::fprintf(stderr, "%s\n", message.c_str());
}

}  // namespace voxgrasp
