#pragma once
// Plain values and strings to and from a byte buffer, in the machine's native
// byte order: the building blocks of the record payloads and the journal
// framing (montecarlo/record.h, montecarlo/journal.h).

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace corridor::montecarlo {

// Appends plain values and strings to a byte buffer.
class ByteEncoder {
 public:
  template <class T>
  void Put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const char*>(&v);
    out_.append(p, sizeof(T));
  }
  // A length (u64) followed by the bytes.
  void PutString(const std::string& s) {
    Put<std::uint64_t>(s.size());
    out_.append(s);
  }
  // A count (u64) followed by the values.
  void PutDoubles(const std::vector<double>& v) {
    Put<std::uint64_t>(v.size());
    out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
  }
  std::string Take() { return std::move(out_); }

 private:
  std::string out_;
};

// Reads back what ByteEncoder wrote. Every read throws std::runtime_error
// when the buffer is too short.
class ByteDecoder {
 public:
  explicit ByteDecoder(const std::string& in) : in_(in) {}
  template <class T>
  T Get() {
    static_assert(std::is_trivially_copyable_v<T>);
    Need(sizeof(T));
    T v;
    std::memcpy(&v, in_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::string GetString() {
    const auto n = Get<std::uint64_t>();
    Need(n);
    std::string s = in_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  std::vector<double> GetDoubles() {
    const auto n = Get<std::uint64_t>();
    if (n > (in_.size() - pos_) / sizeof(double)) {
      throw std::runtime_error("journal record too short");
    }
    std::vector<double> v(n);
    std::memcpy(v.data(), in_.data() + pos_, n * sizeof(double));
    pos_ += n * sizeof(double);
    return v;
  }
  std::size_t remaining() const { return in_.size() - pos_; }
  bool done() const { return pos_ == in_.size(); }

 private:
  void Need(std::uint64_t n) const {
    if (n > in_.size() - pos_) throw std::runtime_error("journal record too short");
  }
  const std::string& in_;
  std::size_t pos_ = 0;
};

}  // namespace corridor::montecarlo
