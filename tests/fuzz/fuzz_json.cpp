// libFuzzer harness: the request reader's JSON parser (api/json_events.hpp) against nlohmann's.
// Both must accept the same texts with the same events and refuse the same texts (a NUL byte
// excepted, which ours refuses where it stands); an error's position must lie in the text.
#include <cstddef>
#include <cstdint>
#include <string>

#include "tests/json_recorders.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  cbt::test::Recorder ours;
  if (!cbt::test::parsers_agree(text, ours)) __builtin_trap();
  if (!ours.message.empty() && (ours.position < 1 || ours.position > size + 1)) __builtin_trap();
  return 0;
}
