// libFuzzer target for the frame parser (omni_protocol/parser.hpp): arbitrary
// byte streams, fed in chunks whose sizes come from the input itself. Checks
// the parser's own invariants on top of ASan/UBSan: every frame it passes on
// has a known type, the exact payload size for it, re-encodes to a valid frame,
// and decodes with unpack(); the counters add up.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "omni_protocol/parser.hpp"
#include "omni_protocol/protocol.hpp"

using namespace omni::protocol;

namespace {

void check(bool ok) {
  if (!ok) std::abort();
}

bool unpackAny(const Frame& f) {
  switch (static_cast<MsgType>(f.type)) {
    case MsgType::kHello: {
      HelloMsg m;
      return unpack(f, m);
    }
    case MsgType::kSetSpeeds: {
      SetSpeedsMsg m;
      return unpack(f, m);
    }
    case MsgType::kSetGains: {
      SetGainsMsg m;
      return unpack(f, m);
    }
    case MsgType::kHeartbeat: {
      HeartbeatMsg m;
      return unpack(f, m);
    }
    case MsgType::kInfo: {
      InfoMsg m;
      return unpack(f, m);
    }
    case MsgType::kTelemetry: {
      TelemetryMsg m;
      return unpack(f, m);
    }
    case MsgType::kStatus: {
      StatusMsg m;
      return unpack(f, m);
    }
    case MsgType::kHeartbeatEcho: {
      HeartbeatEchoMsg m;
      return unpack(f, m);
    }
    case MsgType::kAck: {
      AckMsg m;
      return unpack(f, m);
    }
    case MsgType::kFaults: {
      FaultsMsg m;
      return unpack(f, m);
    }
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FrameParser parser;
  std::size_t frames = 0;
  std::size_t i = 0;
  while (i < size) {
    const std::size_t chunk = 1 + (data[i] % 97);  // split reads of varying sizes
    const std::size_t n = chunk < size - i ? chunk : size - i;
    frames += parser.feed(data + i, n, [](const Frame& f) {
      check(payloadSize(f.type) != 0);
      check(f.payload_size == payloadSize(f.type));
      check(unpackAny(f));
      WireFrame w;
      check(encodeFrame(f.type, f.seq, f.payload.data(), f.payload_size, w));
      FrameParser again;
      std::size_t k = 0;
      again.feed(w.bytes.data(), w.size, [&](const Frame& g) {
        check(g.type == f.type && g.seq == f.seq && g.payload_size == f.payload_size &&
              std::memcmp(g.payload.data(), f.payload.data(), f.payload_size) == 0);
        ++k;
      });
      check(k == 1);
    });
    i += n;
  }
  const ParserCounters& c = parser.counters();
  check(c.bytes == size);
  check(c.frames_ok == frames);
  // COBS decoder alone on the raw input must respect its capacity.
  std::uint8_t out[kMaxBodySize];
  const std::size_t m = cobsDecode(data, size < 300 ? size : 300, out, sizeof out);
  check(m <= sizeof out);
  return 0;
}
