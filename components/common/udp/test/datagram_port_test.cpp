#include "antiswing/udp/datagram_port.hpp"

#include <gtest/gtest.h>
#include <poll.h>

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

/// The steady clock in ns (CLOCK_MONOTONIC, what runtime::SteadyClock reads).
std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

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

// A datagram that waited in the socket buffer carries the kernel's arrival time, not the time
// it was read (the bridge's sample time is the arrival minus the server's latency: a read one
// poll period later must not shift it). On the steady clock: after the send, not after the
// moment poll(2) saw it waiting, and 30 ms before the read.
TEST(UdpPort, ADatagramCarriesItsKernelArrivalTimeNotTheTimeItWasRead) {
  UdpPort a(loopback());
  UdpPort b(loopback());
  // Linux turns receive stamps on for the whole machine lazily, the first time a socket asks
  // (net_enable_timestamp defers it to a work item); a datagram that arrives before that work
  // has run is stamped when it is read (net/socket.c, __sock_recv_timestamp: "Race occurred
  // between timestamp enabling and packet receiving"). On a machine where no other socket has
  // them on, that is this test's own. So first wait, with a timeout, until a datagram that
  // waited 2 ms is stamped before its read; without kernel stamps that never comes and the
  // checks below fail.
  const auto primed_by = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (std::chrono::steady_clock::now() < primed_by) {
    ASSERT_TRUE(a.send_to(b.local_endpoint(), std::vector<std::uint8_t>(1, 0)));
    pollfd wait{b.native_handle(), POLLIN, 0};
    ASSERT_EQ(::poll(&wait, 1, 5000), 1);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    const std::int64_t read_at = steady_ns();
    const auto primer = b.receive();
    ASSERT_TRUE(primer.has_value());
    if (primer->received_ns.has_value() && read_at - *primer->received_ns >= 1'000'000) break;
  }
  const std::int64_t t_send = steady_ns();
  ASSERT_TRUE(a.send_to(b.local_endpoint(), std::vector<std::uint8_t>(8, 1)));
  pollfd pfd{b.native_handle(), POLLIN, 0};
  ASSERT_EQ(::poll(&pfd, 1, 5000), 1);  // it has arrived (and is still waiting)
  const std::int64_t t_waiting = steady_ns();
  std::this_thread::sleep_for(std::chrono::milliseconds(30));  // the datagram waits: the case under test
  const std::int64_t t_read = steady_ns();
  const auto d = b.receive();
  ASSERT_TRUE(d.has_value());
  ASSERT_TRUE(d->received_ns.has_value());
  constexpr std::int64_t kClockPair = 1'000'000;  // ns: reading CLOCK_REALTIME and CLOCK_MONOTONIC is not atomic
  EXPECT_GE(*d->received_ns, t_send - kClockPair);
  EXPECT_LE(*d->received_ns, t_waiting + kClockPair);
  EXPECT_GE(t_read - *d->received_ns, 29'000'000 - kClockPair);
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
  EXPECT_FALSE(d->received_ns.has_value());  // no arrival clock in memory: the reader's time stands for it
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
