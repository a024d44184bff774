#pragma once
/// The project's DDS profiles (config/dds/) and how every process picks them up.
/// Rule (docs/dds.md): unless the user chose a profile (FASTRTPS_DEFAULT_PROFILES_FILE,
/// CYCLONEDDS_URI already set), every antiswing process uses the loopback profiles.
#include <filesystem>
#include <string>

namespace antiswing::bus {

/// Directory holding fastdds_loopback.xml and cyclonedds_loopback.xml. Looked up in order:
/// $ANTISWING_DDS_CONFIG_DIR; <dir of the executable>/../share/antiswing/dds (installed);
/// the source tree's config/dds (path compiled into the build tree). Throws
/// std::runtime_error when none holds the loopback files.
std::filesystem::path dds_config_dir();

/// The repository (or install) root that config files are resolved against: the parent of the
/// config/ directory holding the DDS profiles (dds_config_dir()/../..). Empty if no profile
/// directory was found (dds_config_dir() would throw). One definition for every process.
std::filesystem::path config_root();

/// What apply_default_dds_profiles() left in the environment.
struct DdsProfiles {
  std::string fastdds_profiles_file;  ///< value of FASTRTPS_DEFAULT_PROFILES_FILE
  std::string cyclonedds_uri;         ///< value of CYCLONEDDS_URI
  bool fastdds_defaulted = false;     ///< true if this call set it to the loopback file
  bool cyclone_defaulted = false;     ///< true if this call set it to the loopback file
};

/// Sets FASTRTPS_DEFAULT_PROFILES_FILE and CYCLONEDDS_URI to the loopback profiles unless they
/// are set. Call before the first participant is created (FastDdsBus and CycloneParticipant do)
/// and before any thread is started (it calls setenv). Idempotent.
DdsProfiles apply_default_dds_profiles();

}  // namespace antiswing::bus
