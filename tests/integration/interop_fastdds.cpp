// Fast DDS side of the cross-vendor test (see interop_main.inc).
#include "antiswing/bus/fastdds_bus.hpp"
#include "interop_fields.hpp"

namespace {
namespace msg = antiswing::msg;
namespace bus = antiswing::bus;

class Participant {
 public:
  explicit Participant(int domain) : bus_(domain, "interop_fastdds") {}
  template <class T>
  bus::Publisher<T> publisher(const bus::Topic<T>& t) {
    return bus_.publisher(t);
  }
  template <class T>
  bus::Subscriber<T> subscriber(const bus::Topic<T>& t) {
    return bus_.subscriber(t);
  }

 private:
  bus::FastDdsBus bus_;
};

#define AS_FILL(f) filler(#f, target.f());
#define AS_CHECK(f) checker(#f, m.f());

#define AS_MAKE_WRITER(Type, Topic, seed_value)                                               \
  [&dp](std::uint32_t type_seed) {                                                            \
    auto pub = std::make_shared<bus::Publisher<msg::Type>>(dp.publisher(bus::topics::Topic)); \
    auto m = std::make_shared<msg::Type>();                                                   \
    antiswing::interop::Filler filler(type_seed);                                             \
    msg::Type& target = *m;                                                                   \
    AS_FIELDS_##Type(AS_FILL) return WriterEntry{#Type, [pub, m] { pub->publish(*m); },       \
                                                 [pub] { return pub->matched_readers(); }};   \
  }(seed_value)

#define AS_MAKE_READER(Type, Topic, seed_value)                                                 \
  [&dp](std::uint32_t type_seed) {                                                              \
    auto sub = std::make_shared<bus::Subscriber<msg::Type>>(dp.subscriber(bus::topics::Topic)); \
    return ReaderEntry{#Type, [sub, type_seed](std::string& field) {                            \
                         if (sub->poll() == 0 && !sub->has_sample()) return -1;                 \
                         msg::Type m = sub->latest();                                           \
                         antiswing::interop::Checker checker(type_seed);                        \
                         AS_FIELDS_##Type(AS_CHECK) field = checker.first_bad();                \
                         return checker.ok() ? 0 : 1;                                           \
                       }};                                                                      \
  }(seed_value)

}  // namespace

#include "interop_main.inc"
