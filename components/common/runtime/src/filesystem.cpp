#include "antiswing/runtime/filesystem.hpp"

#include <linux/magic.h>
#include <sys/vfs.h>

#include <cstdio>
#include <system_error>

namespace antiswing::runtime {

std::string filesystem_name(std::int64_t f_type) {
  switch (f_type) {
    case TMPFS_MAGIC: return "tmpfs";
    case RAMFS_MAGIC: return "ramfs";
    case SYSFS_MAGIC: return "sysfs";
    case EXT4_SUPER_MAGIC: return "ext4";  // ext2 and ext3 share it
    case XFS_SUPER_MAGIC: return "xfs";
    case BTRFS_SUPER_MAGIC: return "btrfs";
    case OVERLAYFS_SUPER_MAGIC: return "overlay";
    case NFS_SUPER_MAGIC: return "nfs";
    case F2FS_SUPER_MAGIC: return "f2fs";
    case FUSE_SUPER_MAGIC: return "fuse";
    case PROC_SUPER_MAGIC: return "proc";
    default: break;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "0x%llx", static_cast<unsigned long long>(f_type));
  return buf;
}

bool is_memory_filesystem(std::int64_t f_type) {
  return f_type == TMPFS_MAGIC || f_type == RAMFS_MAGIC || f_type == SYSFS_MAGIC;
}

std::optional<FilesystemInfo> filesystem_of(const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::path p = std::filesystem::absolute(path, ec);
  if (ec) p = path;
  for (;;) {
    struct statfs st {};
    if (::statfs(p.c_str(), &st) == 0) {
      const auto f_type = static_cast<std::int64_t>(st.f_type);
      return FilesystemInfo{filesystem_name(f_type), is_memory_filesystem(f_type), p};
    }
    if (!p.has_relative_path()) return std::nullopt;  // the root itself failed
    p = p.parent_path();
  }
}

std::optional<std::string> emulation_path_warning(const std::string& key, const std::filesystem::path& path) {
  const auto fs = filesystem_of(path);
  if (!fs || fs->memory) return std::nullopt;
  return key + " " + path.string() + " is on " + fs->name +
         ", not on a memory filesystem (tmpfs, e.g. /dev/shm): its writes go through the disk's journal and can "
         "stall a real-time loop for 100s of ms (docs/tools.md, \"The hil flight\")";
}

}  // namespace antiswing::runtime
