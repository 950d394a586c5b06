#include "common/os/paths.h"

#include <cstdlib>
#include <filesystem>

namespace erc {
namespace {

std::filesystem::path own_folder() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::current_path() : self.parent_path();
}

}  // namespace

std::string program_path(std::string_view name) {
  if (const char* dir = std::getenv("ERC_BIN_DIR"); dir != nullptr && *dir != '\0') {
    return (std::filesystem::path(dir) / name).string();
  }
  return (own_folder() / name).string();
}

std::string data_path(std::string_view relative) {
  return (own_folder().parent_path() / "share" / "erc" / relative).lexically_normal().string();
}

std::string default_dds_profiles() {
  if (const char* env = std::getenv("ERC_DDS_PROFILES"); env != nullptr && *env != '\0') return env;
  return data_path("dds/erc_profiles.xml");
}

}  // namespace erc
