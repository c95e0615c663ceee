// What the libFuzzer targets of fuzz/ share: the verdict on an input.
//
// A reader refuses bad input by throwing a std::exception (its documented contract): that is a
// pass. Everything else is a finding, which libFuzzer reports as a crash and saves as a
// reproducer: a sanitizer report, a signal, an abort, an exception that is no std::exception
// (it leaves LLVMFuzzerTestOneInput and ends in std::terminate), a timeout (-timeout), an
// allocation beyond -malloc_limit_mb, and a violated property of an accepted input, which the
// targets check with require() (e.g. a table that parses must format and parse back to itself).
//
// With FVS_FUZZ_STRICT=1 in the environment a refusal must also name the input's source (the
// file name the readers put in front of every message); off by default, for exploring messages.
#ifndef FUZZY_VISUAL_SERVO_FUZZ_FUZZ_SUPPORT_H
#define FUZZY_VISUAL_SERVO_FUZZ_FUZZ_SUPPORT_H

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <typeinfo>

namespace fvs_fuzz
{
/// Ends the run as a finding; libFuzzer saves the input as crash-<sha1>.
[[noreturn]] inline void finding(const std::string& what)
{
  std::fprintf(stderr, "==fvs_fuzz== FINDING: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

inline void require(bool holds, const std::string& what)
{
  if (!holds)
    finding(what);
}

inline bool strict()
{
  static const bool on = [] {
    const char* v = std::getenv("FVS_FUZZ_STRICT");
    return v && std::strcmp(v, "0") != 0;
  }();
  return on;
}

/// Runs read(); true when it refused the input with a std::exception. Any other exception
/// propagates and so is a finding. source: what a strict refusal must name; empty for none.
template <class Read>
bool refused(const std::string& source, Read read)
{
  try
  {
    read();
    return false;
  }
  catch (const std::exception& e)
  {
    if (strict() && !source.empty() && std::string(e.what()).find(source) == std::string::npos)
      finding(std::string("refusal does not name ") + source + " (" + typeid(e).name() + "): " + e.what());
    return true;
  }
}

inline std::string asText(const std::uint8_t* data, std::size_t size)
{
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// Reads the fuzz input front to back; past its end every read gives zeros.
class ByteReader
{
public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  std::uint32_t uint(int bytes)
  {
    std::uint32_t v = 0;
    for (int i = 0; i < bytes; ++i)
      v |= std::uint32_t(byte()) << (8 * i);
    return v;
  }
  float real()
  {
    const std::uint32_t bits = uint(4);
    float f;
    std::memcpy(&f, &bits, sizeof f);
    return f;
  }
  void skip(std::size_t n) { pos_ += std::min(n, remaining()); }
  std::size_t remaining() const { return size_ - pos_; }
  const std::uint8_t* rest() const { return data_ + pos_; }

private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

}  // namespace fvs_fuzz

#endif  // FUZZY_VISUAL_SERVO_FUZZ_FUZZ_SUPPORT_H
