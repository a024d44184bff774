#pragma once
/// Which filesystem holds a path (statfs(2)): the hardware-emulation paths of the hil graph (a
/// directory standing in for sysfs PWM, a FIFO standing in for an evdev device) belong on a
/// memory filesystem, as the real sysfs and device nodes are. On a disk filesystem (ext4, xfs,
/// ...) each write of a file goes through the journal: the mixer's 250 Hz PWM writes stalled for
/// up to 0.66 s on ext4 (docs/tools.md, "The hil flight").
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace antiswing::runtime {

/// The filesystem a path is on.
struct FilesystemInfo {
  std::string name;               ///< "tmpfs", "ext4", ..., or "0x<f_type>" when unknown
  bool memory = false;            ///< tmpfs, ramfs or sysfs: no journal, no block device behind it
  std::filesystem::path checked;  ///< the existing path statfs was asked about
};

/// The name of a statfs f_type ("tmpfs", "ext4" for ext2/3/4, "xfs", ...; "0x<hex>" if unknown).
std::string filesystem_name(std::int64_t f_type);

/// True for tmpfs (also /dev/shm and devtmpfs), ramfs and sysfs.
bool is_memory_filesystem(std::int64_t f_type);

/// The filesystem of `path`, or of its nearest existing ancestor when `path` does not exist yet
/// (a directory a component creates later). A relative path is relative to the working
/// directory. std::nullopt when statfs fails on every candidate.
std::optional<FilesystemInfo> filesystem_of(const std::filesystem::path& path);

/// One warning line when `path` (named by config key `key`) is not on a memory filesystem;
/// std::nullopt when it is, or when its filesystem cannot be told.
std::optional<std::string> emulation_path_warning(const std::string& key, const std::filesystem::path& path);

}  // namespace antiswing::runtime
