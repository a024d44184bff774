#pragma once
/// The live view's WebSocket transport (websocketpp on Boost.Asio, loopback only), driven by
/// poll() from the owner's loop: no thread of its own. Accepts only clients that offer the
/// subprotocol it is given (foxglove.websocket.v1) and selects it. C++17 header (websocketpp
/// 0.8 does not build as C++20), kept free of websocketpp types.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

namespace antiswing::recording {

class WsTransport {
 public:
  class Handler {
   public:
    virtual ~Handler() = default;
    virtual void ws_open(std::uint64_t client) = 0;
    virtual void ws_close(std::uint64_t client) = 0;
    virtual void ws_text(std::uint64_t client, const std::string& text) = 0;
    virtual void ws_binary(std::uint64_t client, const std::uint8_t* data, std::size_t size) = 0;
  };

  /// Listens on 127.0.0.1:`port` (0: a free port, see port()). Throws std::runtime_error.
  WsTransport(std::uint16_t port, std::string subprotocol, Handler& handler);
  ~WsTransport();
  WsTransport(const WsTransport&) = delete;
  WsTransport& operator=(const WsTransport&) = delete;

  /// Runs every ready handler (accept, read, write) without blocking.
  void poll();
  void send_text(std::uint64_t client, const std::string& text);
  void send_binary(std::uint64_t client, const std::uint8_t* data, std::size_t size);
  std::uint16_t port() const;
  std::size_t connections() const;
  /// Message frames not sent because the client's send buffer held more than kMaxBufferedBytes.
  std::uint64_t dropped_frames() const;
  static constexpr std::size_t kMaxBufferedBytes = 8u << 20;
  /// Closes every connection and stops listening.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace antiswing::recording
