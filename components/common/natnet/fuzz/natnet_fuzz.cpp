// libFuzzer target of the NatNet decoders: any bytes, every supported version, every message
// decoder. The decoders must never crash, read out of bounds or leave an error untyped; a
// successful frame decode must re-encode (supported versions) to a packet that decodes again.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "antiswing/natnet/natnet.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace antiswing::natnet;
  const std::span<const std::uint8_t> bytes(data, size);
  for (const Version v : {kV30, kV31, kV40, kV41, Version{4, 2}}) {
    const DecodeResult f = decode_frame(bytes, v);
    if (f.ok() == (f.code != Error::kNone)) std::abort();
    if (f.ok() && v <= kV41) {
      const auto again = encode_frame(*f.frame, v);
      if (!again.empty() && !decode_frame(again, v).ok()) std::abort();
    }
    const auto m = decode_model_definitions(bytes, v);
    if (m.ok() == (m.code != Error::kNone)) std::abort();
  }
  const auto s = decode_server_info(bytes);
  if (s.ok() == (s.code != Error::kNone)) std::abort();
  const auto c = decode_connect(bytes);
  if (c.ok() == (c.code != Error::kNone)) std::abort();
  return 0;
}
