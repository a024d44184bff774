// The default configuration sends nothing off loopback.
// Fast DDS: every UDP socket a participant opens is bound to 127.0.0.1 (none to 0.0.0.0,
// no multicast), read from /proc/net/udp{,6} for this process's sockets.
// Cyclone DDS 0.10 binds its receive sockets to 0.0.0.0 whatever it is told, so for it the
// test checks the configuration (interface and peers loopback, multicast off) and its
// effect (no socket on the SPDP multicast discovery ports). The suite runs in a private
// network namespace (deploy/test.sh) for that reason.
#include <gtest/gtest.h>

#include <dirent.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "antiswing/bus/cyclone.hpp"
#include "antiswing/bus/dds_profiles.hpp"
#include "antiswing/bus/fastdds_bus.hpp"
#include "antiswing/mocap_bridge_node/udp_ports.hpp"
#include "udp_sink.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

namespace {
using namespace std::chrono_literals;

struct UdpSocket {
  std::string local_hex;  // address part of local_address, e.g. 0100007F
  unsigned port = 0;
  bool v6 = false;
};

std::set<std::string> own_socket_inodes() {
  std::set<std::string> out;
  DIR* d = opendir("/proc/self/fd");
  if (d == nullptr) return out;
  while (dirent* e = readdir(d)) {
    char target[256];
    const std::string path = std::string("/proc/self/fd/") + e->d_name;
    const ssize_t n = readlink(path.c_str(), target, sizeof target - 1);
    if (n <= 0) continue;
    const std::string t(target, static_cast<std::size_t>(n));
    if (t.rfind("socket:[", 0) == 0) out.insert(t.substr(8, t.size() - 9));
  }
  closedir(d);
  return out;
}

std::vector<UdpSocket> own_udp_sockets() {
  const auto inodes = own_socket_inodes();
  std::vector<UdpSocket> out;
  for (const char* file : {"/proc/net/udp", "/proc/net/udp6"}) {
    std::ifstream in(file);
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      std::istringstream ls(line);
      std::string sl, local, remote, st, queues, tr, retr, uid, timeout, inode;
      ls >> sl >> local >> remote >> st >> queues >> tr >> retr >> uid >> timeout >> inode;
      if (inodes.count(inode) == 0) continue;
      const auto colon = local.find(':');
      out.push_back({local.substr(0, colon), static_cast<unsigned>(std::stoul(local.substr(colon + 1), nullptr, 16)),
                     std::string(file).back() == '6'});
    }
  }
  return out;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Loopback, FastDdsParticipantsBindOnlyTo127001) {
  ::unsetenv("FASTRTPS_DEFAULT_PROFILES_FILE");
  const auto before = own_udp_sockets();
  ASSERT_TRUE(before.empty()) << "test process already has UDP sockets";
  constexpr int kDomain = 70;
  antiswing::bus::FastDdsBus a(kDomain, "loopback_a");
  antiswing::bus::FastDdsBus b(kDomain, "loopback_b");
  auto pub = a.publisher(antiswing::bus::topics::kMotors);
  auto sub = b.subscriber(antiswing::bus::topics::kMotors);
  ASSERT_TRUE(pub.wait_for_readers(1, 10s));  // discovery really ran over these sockets

  const auto qos = a.participant()->get_qos();
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  EXPECT_TRUE(qos.wire_protocol().builtin.metatrafficMulticastLocatorList.empty());
  // A participant that joins a running graph (a restarted component) is matched when the
  // others next announce themselves: every 0.5 s, not Fast DDS's default 3 s (docs/dds.md).
  const auto& period = qos.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod;
  EXPECT_EQ(period.seconds, 0);
  EXPECT_EQ(period.nanosec, 500'000'000u);

  const auto sockets = own_udp_sockets();
  ASSERT_FALSE(sockets.empty()) << "expected the participants' UDP sockets";
  for (const auto& s : sockets) {
    EXPECT_FALSE(s.v6) << "IPv6 socket on port " << s.port;
    EXPECT_EQ(s.local_hex, "0100007F") << "socket on port " << s.port << " bound to " << s.local_hex
                                       << " (0100007F = 127.0.0.1)";
  }
}

TEST(Loopback, CycloneConfigurationIsLoopbackOnlyWithoutMulticast) {
  const std::string xml = read_file(std::string(ANTISWING_SOURCE_DIR) + "/config/dds/cyclonedds_loopback.xml");
  ASSERT_FALSE(xml.empty());
  // Strip comments so that only effective elements count.
  const std::string body = std::regex_replace(xml, std::regex("<!--[\\s\\S]*?-->"), "");
  const std::regex iface(R"(<NetworkInterface\s+([^>]*)/>)");
  int ifaces = 0;
  for (auto it = std::sregex_iterator(body.begin(), body.end(), iface); it != std::sregex_iterator(); ++it) {
    ++ifaces;
    EXPECT_EQ((*it)[1].str().find("address=\"127.0.0.1\""), 0u) << (*it)[0];
  }
  EXPECT_EQ(ifaces, 1);
  EXPECT_NE(body.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_NE(body.find("<ParticipantIndex>auto</ParticipantIndex>"), std::string::npos);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(body, m, std::regex(R"(<MaxAutoParticipantIndex>(\d+)</MaxAutoParticipantIndex>)")));
  EXPECT_GE(std::stoi(m[1].str()), 32);
  const std::regex peer(R"re(<Peer\s+address="([^"]*)")re");
  int peers = 0;
  for (auto it = std::sregex_iterator(body.begin(), body.end(), peer); it != std::sregex_iterator(); ++it) {
    ++peers;
    EXPECT_EQ((*it)[1].str(), "127.0.0.1");
  }
  EXPECT_EQ(peers, 1);
  EXPECT_EQ(body.find("autodetermine=\"true\""), std::string::npos);
}

TEST(Loopback, CycloneUsesTheLoopbackConfigByDefaultAndOpensNoMulticastDiscoveryPort) {
  ::unsetenv("CYCLONEDDS_URI");
  const auto profiles = antiswing::bus::apply_default_dds_profiles();
  EXPECT_TRUE(profiles.cyclone_defaulted);
  EXPECT_NE(profiles.cyclonedds_uri.find("config/dds/cyclonedds_loopback.xml"), std::string::npos);
  constexpr int kDomain = 71;
  // A malformed or unknown element would make participant creation fail: the config is valid.
  antiswing::bus::CycloneParticipant dp(kDomain);
  auto pub = dp.publisher(antiswing::bus::cyclone_topics::kMotors);
  auto sub = dp.subscriber(antiswing::bus::cyclone_topics::kMotors);
  ASSERT_TRUE(pub.wait_for_readers(1, 10s));
  const unsigned spdp_multicast_port = 7400 + 250 * kDomain;      // DDSI-RTPS PB + DG * d + d0
  const unsigned user_multicast_port = 7400 + 250 * kDomain + 1;  // ... + d2
  const auto sockets = own_udp_sockets();
  ASSERT_FALSE(sockets.empty());
  for (const auto& s : sockets) {
    EXPECT_NE(s.port, spdp_multicast_port);
    EXPECT_NE(s.port, user_multicast_port);
  }
}

// NatNet: the simulator's server sockets (command and data/send) and the bridge's sockets of
// the default configurations bind to 127.0.0.1 only, never 0.0.0.0.
TEST(Loopback, NatNetSocketsOfSimulatorAndBridgeBindOnlyTo127001) {
  const auto before = own_udp_sockets();
  antiswing::sim::NatNetOutConfig sim_cfg;
  antiswing::mocap_bridge_node::MocapBridgeConfig bridge_cfg;
  {
    antiswing::udp::UdpOptions probe;
    probe.bind_address = "127.0.0.1";
    sim_cfg.command_port = antiswing::udp::UdpPort(probe).local_endpoint().port;  // free ports: tests run in parallel
    bridge_cfg.data_port = antiswing::udp::UdpPort(probe).local_endpoint().port;
  }
  const auto sim = antiswing::sim::open_natnet_udp(sim_cfg);
  const auto bridge = antiswing::mocap_bridge_node::open_udp_ports(bridge_cfg);
  const auto sockets = own_udp_sockets();
  ASSERT_EQ(sockets.size(), before.size() + 4) << "simulator command + data, bridge command + data";
  for (const auto& s : sockets) {
    EXPECT_FALSE(s.v6) << "IPv6 socket on port " << s.port;
    EXPECT_EQ(s.local_hex, "0100007F") << "socket on port " << s.port << " bound to " << s.local_hex;
  }
}

}  // namespace
