#include "antiswing/bus/dds_profiles.hpp"

#include <unistd.h>

#include <array>
#include <cstdlib>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "antiswing/bus/build_paths.hpp"

namespace antiswing::bus {
namespace {

bool holds_profiles(const std::filesystem::path& dir) {
  std::error_code ec;
  return std::filesystem::is_regular_file(dir / "fastdds_loopback.xml", ec) &&
         std::filesystem::is_regular_file(dir / "cyclonedds_loopback.xml", ec);
}

std::filesystem::path executable_dir() {
  std::array<char, 4096> buf{};
  const ssize_t n = ::readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  if (n <= 0) return {};
  return std::filesystem::path(std::string(buf.data(), static_cast<std::size_t>(n))).parent_path();
}

}  // namespace

std::filesystem::path dds_config_dir() {
  std::vector<std::filesystem::path> candidates;
  if (const char* env = std::getenv("ANTISWING_DDS_CONFIG_DIR"); env != nullptr && *env != '\0') {
    candidates.emplace_back(env);
  }
  if (const auto exe = executable_dir(); !exe.empty()) candidates.push_back(exe / ".." / "share" / "antiswing" / "dds");
  candidates.emplace_back(kSourceDdsConfigDir);
  for (const auto& c : candidates) {
    if (holds_profiles(c)) return std::filesystem::weakly_canonical(c);
  }
  std::string tried;
  for (const auto& c : candidates) tried += (tried.empty() ? "" : ", ") + c.string();
  throw std::runtime_error("DDS profiles: fastdds_loopback.xml / cyclonedds_loopback.xml not found in " + tried);
}

std::filesystem::path config_root() {
  try {
    return dds_config_dir().parent_path().parent_path();
  } catch (const std::runtime_error&) {
    return {};
  }
}

DdsProfiles apply_default_dds_profiles() {
  DdsProfiles out;
  const char* fast = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE");
  const char* cyc = std::getenv("CYCLONEDDS_URI");
  const bool need_fast = fast == nullptr || *fast == '\0';
  const bool need_cyc = cyc == nullptr || *cyc == '\0';
  if (need_fast || need_cyc) {
    const std::filesystem::path dir = dds_config_dir();
    if (need_fast) {
      ::setenv("FASTRTPS_DEFAULT_PROFILES_FILE", (dir / "fastdds_loopback.xml").c_str(), 1);
      out.fastdds_defaulted = true;
    }
    if (need_cyc) {
      ::setenv("CYCLONEDDS_URI", ("file://" + (dir / "cyclonedds_loopback.xml").string()).c_str(), 1);
      out.cyclone_defaulted = true;
    }
  }
  out.fastdds_profiles_file = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE");
  out.cyclonedds_uri = std::getenv("CYCLONEDDS_URI");
  return out;
}

}  // namespace antiswing::bus
