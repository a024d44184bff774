// Cyclone DDS (C API) side of the cross-vendor test (see interop_main.inc).
#include "antiswing/bus/cyclone.hpp"
#include "interop_fields.hpp"

namespace {
namespace bus = antiswing::bus;

using Participant = bus::CycloneParticipant;

#define AS_FILL(f) filler(#f, target.f);
#define AS_CHECK(f) checker(#f, m.f);

#define AS_MAKE_WRITER(Type, Topic, seed_value)                                                                  \
  [&dp](std::uint32_t type_seed) {                                                                               \
    auto pub = std::make_shared<bus::Publisher<antiswing_msg_##Type>>(dp.publisher(bus::cyclone_topics::Topic)); \
    auto m = std::make_shared<antiswing_msg_##Type>(antiswing_msg_##Type{});                                     \
    antiswing::interop::Filler filler(type_seed);                                                                \
    antiswing_msg_##Type& target = *m;                                                                           \
    AS_FIELDS_##Type(AS_FILL) return WriterEntry{#Type, [pub, m] { pub->publish(*m); },                          \
                                                 [pub] { return pub->matched_readers(); }};                      \
  }(seed_value)

#define AS_MAKE_READER(Type, Topic, seed_value)                                                                    \
  [&dp](std::uint32_t type_seed) {                                                                                 \
    auto sub = std::make_shared<bus::Subscriber<antiswing_msg_##Type>>(dp.subscriber(bus::cyclone_topics::Topic)); \
    return ReaderEntry{#Type, [sub, type_seed](std::string& field) {                                               \
                         if (sub->poll() == 0 && !sub->has_sample()) return -1;                                    \
                         antiswing_msg_##Type m = sub->latest();                                                   \
                         antiswing::interop::Checker checker(type_seed);                                           \
                         AS_FIELDS_##Type(AS_CHECK) field = checker.first_bad();                                   \
                         return checker.ok() ? 0 : 1;                                                              \
                       }};                                                                                         \
  }(seed_value)

}  // namespace

#include "interop_main.inc"
