// Built as C++17 (websocketpp 0.8.2 does not compile as C++20).
#include "antiswing/recording/ws_transport.hpp"

#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include <algorithm>
#include <map>
#include <stdexcept>

namespace antiswing::recording {

using Server = websocketpp::server<websocketpp::config::asio>;

struct WsTransport::Impl {
  Impl(std::string proto, Handler& h) : subprotocol(std::move(proto)), handler(h) {}
  boost::asio::io_context io;
  Server server;
  std::string subprotocol;
  Handler& handler;
  std::uint64_t next_id = 1;
  std::map<websocketpp::connection_hdl, std::uint64_t, std::owner_less<websocketpp::connection_hdl>> ids;
  std::map<std::uint64_t, websocketpp::connection_hdl> hdls;
  std::uint16_t port = 0;
  std::uint64_t dropped = 0;
};

WsTransport::WsTransport(std::uint16_t port, std::string subprotocol, Handler& handler)
    : impl_(std::make_unique<Impl>(std::move(subprotocol), handler)) {
  Impl& d = *impl_;
  d.server.clear_access_channels(websocketpp::log::alevel::all);
  d.server.clear_error_channels(websocketpp::log::elevel::all);
  d.server.init_asio(&d.io);
  d.server.set_reuse_addr(true);
  d.server.set_validate_handler([&d](websocketpp::connection_hdl h) {
    const auto con = d.server.get_con_from_hdl(std::move(h));
    const auto& offered = con->get_requested_subprotocols();
    if (std::find(offered.begin(), offered.end(), d.subprotocol) == offered.end()) {
      con->set_status(websocketpp::http::status_code::bad_request);
      return false;
    }
    con->select_subprotocol(d.subprotocol);
    return true;
  });
  d.server.set_open_handler([&d](const websocketpp::connection_hdl& h) {
    const std::uint64_t id = d.next_id++;
    d.ids[h] = id;
    d.hdls[id] = h;
    d.handler.ws_open(id);
  });
  const auto closed = [&d](const websocketpp::connection_hdl& h) {
    const auto it = d.ids.find(h);
    if (it == d.ids.end()) return;
    const std::uint64_t id = it->second;
    d.ids.erase(it);
    d.hdls.erase(id);
    d.handler.ws_close(id);
  };
  d.server.set_close_handler(closed);
  d.server.set_fail_handler(closed);
  d.server.set_message_handler([&d](const websocketpp::connection_hdl& h, const Server::message_ptr& msg) {
    const auto it = d.ids.find(h);
    if (it == d.ids.end()) return;
    const std::string& p = msg->get_payload();
    if (msg->get_opcode() == websocketpp::frame::opcode::binary) {
      d.handler.ws_binary(it->second, reinterpret_cast<const std::uint8_t*>(p.data()), p.size());
    } else {
      d.handler.ws_text(it->second, p);
    }
  });
  websocketpp::lib::error_code ec;
  d.server.listen(boost::asio::ip::tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), port), ec);
  if (ec)
    throw std::runtime_error("live view: cannot listen on 127.0.0.1:" + std::to_string(port) + ": " + ec.message());
  d.server.start_accept(ec);
  if (ec) throw std::runtime_error("live view: cannot accept: " + ec.message());
  boost::system::error_code bec;
  d.port = d.server.get_local_endpoint(bec).port();
  if (bec) throw std::runtime_error("live view: no local endpoint: " + bec.message());
}

WsTransport::~WsTransport() {
  try {
    stop();
  } catch (...) {  // destructor: nothing more to do
  }
}

void WsTransport::stop() {
  Impl& d = *impl_;
  if (d.server.is_listening()) {
    websocketpp::lib::error_code ec;
    d.server.stop_listening(ec);
  }
  for (const auto& [id, h] : d.hdls) {
    websocketpp::lib::error_code ec;
    d.server.close(h, websocketpp::close::status::going_away, "server stopping", ec);
  }
  d.io.poll();
}

void WsTransport::poll() {
  impl_->io.poll();
  impl_->io.restart();
}

void WsTransport::send_text(std::uint64_t client, const std::string& text) {
  const auto it = impl_->hdls.find(client);
  if (it == impl_->hdls.end()) return;
  websocketpp::lib::error_code ec;
  impl_->server.send(it->second, text, websocketpp::frame::opcode::text, ec);
}

void WsTransport::send_binary(std::uint64_t client, const std::uint8_t* data, std::size_t size) {
  const auto it = impl_->hdls.find(client);
  if (it == impl_->hdls.end()) return;
  websocketpp::lib::error_code ec;
  // A client that does not keep up loses message frames instead of growing our memory.
  const auto con = impl_->server.get_con_from_hdl(it->second, ec);
  if (ec || con->get_buffered_amount() > kMaxBufferedBytes) {
    ++impl_->dropped;
    return;
  }
  impl_->server.send(it->second, data, size, websocketpp::frame::opcode::binary, ec);
}

std::uint16_t WsTransport::port() const { return impl_->port; }
std::size_t WsTransport::connections() const { return impl_->hdls.size(); }
std::uint64_t WsTransport::dropped_frames() const { return impl_->dropped; }

}  // namespace antiswing::recording
