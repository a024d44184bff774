#pragma once
/// Connects the WebSocket transport (C++17, raw pointers) to the Foxglove protocol core:
/// transport events -> WsEvents (the FoxgloveServer), FoxgloveOutbox -> transport sends.
#include "antiswing/recording/foxglove_protocol.hpp"
#include "antiswing/recording/ws_transport.hpp"

namespace antiswing::recording {

class WsBridge final : public WsTransport::Handler, public FoxgloveOutbox {
 public:
  void attach(WsTransport* transport, WsEvents* events) {
    transport_ = transport;
    events_ = events;
  }
  void ws_open(std::uint64_t c) override {
    if (events_) events_->on_open(c);
  }
  void ws_close(std::uint64_t c) override {
    if (events_) events_->on_close(c);
  }
  void ws_text(std::uint64_t c, const std::string& t) override {
    if (events_) events_->on_text(c, t);
  }
  void ws_binary(std::uint64_t c, const std::uint8_t* d, std::size_t n) override {
    if (events_) events_->on_binary(c, std::span<const std::uint8_t>(d, n));
  }
  void send_text(ClientId c, const std::string& t) override {
    if (transport_) transport_->send_text(c, t);
  }
  void send_binary(ClientId c, std::span<const std::uint8_t> b) override {
    if (transport_) transport_->send_binary(c, b.data(), b.size());
  }

 private:
  WsTransport* transport_ = nullptr;
  WsEvents* events_ = nullptr;
};

}  // namespace antiswing::recording
