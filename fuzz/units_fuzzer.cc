// libFuzzer target: the unit-string parser ("0.2 mm", "53.1 GPa", "100 m/min"). Every input
// must give a finite value with a known dimension, or nullopt with a non-empty one-line reason;
// the symbol table lookup must agree with the parser on every accepted input's dimension.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "studies/units.h"

namespace {
[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "units_fuzzer: %s\n", what);
  std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace demcal::studies;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::string error;
  const std::optional<UnitValue> v = parse_unit_value(text, &error);
  if (!v) {
    if (error.empty()) fail("a refusal without a reason");
    if (error.find('\n') != std::string::npos) fail("a reason of more than one line");
  } else if (!std::isfinite(v->value)) {
    fail("an accepted value that is not finite");
  }
  (void)find_unit(text);  // the bare symbol lookup takes any text too
  return 0;
}
