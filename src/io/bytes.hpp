// Fixed-width binary fields, native byte order: the wire form of run summaries
// (run_codec) and of flocksim-mpi's messages. Both ends are the same build, so
// doubles travel bit-exact and need no text round trip.
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

namespace flocksim::bytes {

template <class T>
void put(std::string& out, T v) {
  static_assert(std::is_trivially_copyable_v<T>);
  char raw[sizeof(T)];
  std::memcpy(raw, &v, sizeof(T));
  out.append(raw, sizeof(T));
}

inline void put_string(std::string& out, const std::string& s) {
  put<std::uint64_t>(out, s.size());
  out += s;
}

/// Reads what put/put_string wrote, from `pos` on; throws std::runtime_error
/// ("truncated <what>") rather than read past the end.
struct Reader {
  std::string_view in;
  std::size_t pos = 0;
  const char* what = "message";

  void need(std::size_t n) const {
    if (n > in.size() || pos > in.size() - n) throw std::runtime_error(std::string("truncated ") + what);
  }
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T));
    T v;
    std::memcpy(&v, in.data() + pos, sizeof(T));
    pos += sizeof(T);
    return v;
  }
  std::string get_string() {
    const auto n = get<std::uint64_t>();
    need(n);
    std::string s(in.substr(pos, n));
    pos += n;
    return s;
  }
};

}  // namespace flocksim::bytes
