#include "antiswing/udp/datagram_port.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace antiswing::udp {
namespace {

std::optional<Datagram> receive_within(DatagramPort& p, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (auto d = p.receive()) return d;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return std::nullopt;
}

const std::vector<std::uint8_t> kHello{1, 2, 3, 4, 5};

UdpOptions loopback(std::uint16_t port = 0) {
  UdpOptions o;
  o.bind_address = "127.0.0.1";
  o.port = port;
  return o;
}

TEST(Ipv4, ParsesAndFormatsDottedAddressesOnly) {
  EXPECT_EQ(parse_ipv4("127.0.0.1"), 0x7F000001u);
  EXPECT_EQ(parse_ipv4("239.255.42.99"), 0xEFFF2A63u);
  for (const char* bad : {"", "1.2.3", "1.2.3.4.5", "256.0.0.1", "a.b.c.d", "1.2.3.4 ", "01234.1.1.1", "1..2.3"})
    EXPECT_FALSE(parse_ipv4(bad).has_value()) << bad;
  EXPECT_EQ(format_ipv4(0xEFFF2A63u), "239.255.42.99");
  EXPECT_TRUE((Endpoint{0xEFFF2A63u, 1511}).is_multicast());
  EXPECT_TRUE((Endpoint{0x7F000001u, 1}).is_loopback());
  EXPECT_EQ((Endpoint{0x7F000001u, 1510}).str(), "127.0.0.1:1510");
}

TEST(UdpPort, UnicastOverLoopbackWithSourceEndpointAndTruncationFlag) {
  UdpPort a(loopback());
  UdpOptions ob;
  ob.max_datagram_bytes = 16;
  UdpPort b(ob);
  EXPECT_EQ(a.local_endpoint().address, 0x7F000001u);
  EXPECT_NE(a.local_endpoint().port, 0);
  EXPECT_FALSE(b.receive().has_value());  // non-blocking
  ASSERT_TRUE(a.send_to(b.local_endpoint(), std::vector<std::uint8_t>(40, 7)));
  const auto d = receive_within(b, std::chrono::seconds(2));
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->from, a.local_endpoint());
  EXPECT_TRUE(d->truncated);
  EXPECT_EQ(d->bytes.size(), 16u);
}

TEST(UdpPort, BadAddressesThrowWithTheAddress) {
  UdpOptions bad = loopback();
  bad.bind_address = "localhost";
  EXPECT_THROW(UdpPort{bad}, std::runtime_error);
  try {
    UdpOptions o = loopback();
    o.multicast_group = "300.1.1.1";
    UdpPort p(o);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("300.1.1.1"), std::string::npos) << e.what();
  }
}

TEST(UdpPort, MulticastOnLoopback) {
  UdpOptions rx;
  rx.bind_address = "239.255.42.99";
  rx.multicast_group = "239.255.42.99";
  rx.reuse_address = true;
  std::unique_ptr<UdpPort> r;
  try {
    r = std::make_unique<UdpPort>(rx);
  } catch (const std::runtime_error& e) {
    GTEST_SKIP() << "multicast on lo is not available here (run in a namespace with `ip link set lo multicast on`): "
                 << e.what();
  }
  UdpPort tx(loopback());
  ASSERT_TRUE(tx.send_to({0xEFFF2A63u, r->local_endpoint().port}, kHello));
  const auto d = receive_within(*r, std::chrono::seconds(2));
  if (!d) GTEST_SKIP() << "joined 239.255.42.99 on 127.0.0.1 but nothing was delivered (no multicast on lo)";
  EXPECT_EQ(d->bytes, kHello);
}

TEST(MemoryNetwork, UnicastMulticastEphemeralPortsAndQueueLimit) {
  MemoryNetwork net(2);
  auto server = net.open({0x7F000001u, 1510});
  auto client = net.open({0x7F000001u, 0});
  auto m1 = net.open({0xEFFF2A63u, 1511}, 0xEFFF2A63u);
  auto m2 = net.open({0xEFFF2A63u, 1511}, 0xEFFF2A63u);
  EXPECT_THROW(net.open({0x7F000001u, 1510}), std::runtime_error);
  EXPECT_NE(client->local_endpoint().port, 0);
  EXPECT_TRUE(client->send_to(server->local_endpoint(), kHello));
  const auto d = server->receive();
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->from, client->local_endpoint());
  EXPECT_FALSE(client->send_to({0x7F000001u, 9}, kHello));  // nobody there
  EXPECT_TRUE(server->send_to({0xEFFF2A63u, 1511}, kHello));
  EXPECT_TRUE(m1->receive().has_value());
  EXPECT_TRUE(m2->receive().has_value());
  EXPECT_FALSE(client->receive().has_value());
  for (int i = 0; i < 3; ++i) client->send_to(server->local_endpoint(), kHello);
  EXPECT_EQ(net.dropped(), 1u);
  m1.reset();  // closing deregisters
  EXPECT_TRUE(server->send_to({0xEFFF2A63u, 1511}, kHello));
  EXPECT_TRUE(m2->receive().has_value());
}

}  // namespace
}  // namespace antiswing::udp
