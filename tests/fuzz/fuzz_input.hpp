#pragma once
// What every fuzz target does: turn the bytes into text and run one parser on it. Bad input must
// end in qpath::InputError (a clear message, exit 2 in the tools); any other exception, a crash
// or a sanitizer report is a bug that libFuzzer keeps as a reproducer.

#include <cstddef>
#include <cstdint>
#include <string>

#include "qpath/source_location.hpp"

namespace qpath::fuzz {

template <class Parse>
int run_one(const std::uint8_t* data, std::size_t size, Parse parse) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    parse(text);
  } catch (const InputError&) {
    // Rejected with a message: what bad input should get.
  }
  return 0;
}

}  // namespace qpath::fuzz
