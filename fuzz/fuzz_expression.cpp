// libFuzzer target: the expression parser, with names of every kind in scope.
#include "kanedyn/symbolic/parse.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

namespace {
kanedyn::symbolic::SymbolTable make_symbols() {
  using kanedyn::symbolic::Kind;
  kanedyn::symbolic::SymbolTable s;
  s.add("m", GiNaC::symbol("m"), Kind::parameter, 0);
  s.add("q1", GiNaC::symbol("q1"), Kind::coordinate, 0);
  s.add("q1'", GiNaC::symbol("q1'"), Kind::rate, 0);
  s.add("u1", GiNaC::symbol("u1"), Kind::speed, 0);
  s.add("t", GiNaC::symbol("t"), Kind::time);
  s.add("d", GiNaC::sin(GiNaC::symbol("q1")), Kind::definition);
  s.add("pi", GiNaC::Pi, Kind::constant);
  return s;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const kanedyn::symbolic::SymbolTable symbols = make_symbols();
  try {
    (void)kanedyn::symbolic::parse(std::string(reinterpret_cast<const char*>(data), size),
                                   {&symbols, {"fuzz", 1, 1}, kanedyn::symbolic::kAnyKind, "fuzz"});
  } catch (const kanedyn::Error&) {
  }
  return 0;
}
