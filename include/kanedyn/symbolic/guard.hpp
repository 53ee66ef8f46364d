// The boundary between kanedyn and GiNaC/CLN. Both report what they cannot compute (a pole, 0 to a
// negative power, an integer beyond a machine word, a float overflow) by throwing from deep inside
// an operation, as std::runtime_error, std::domain_error, std::overflow_error or CLN's
// runtime_exception. Every symbolic computation on a user's expressions runs inside `guarded`, so
// that these reach the caller as a kanedyn::Error at the input that caused them, and never as an
// "internal error" (docs/reliability.md). kanedyn's own errors and std::bad_alloc pass unchanged.
#pragma once

#include "kanedyn/error.hpp"

#include <ginac/ginac.h>

#include <cmath>
#include <new>
#include <stdexcept>
#include <string>
#include <utility>

namespace kanedyn::symbolic {

// Runs f(); a GiNaC or CLN exception becomes Error(where, what + ": GiNaC cannot compute it (its message)").
template <class F>
decltype(auto) guarded(const Location& where, const std::string& what, F&& f) {
  try {
    return std::forward<F>(f)();
  } catch (const Error&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(where, what + ": GiNaC cannot compute it (" + e.what() + ")");
  }
}

// The value of e with `values` substituted, in double precision (NaN if a symbol is left over);
// GiNaC's failures while evaluating (log(0), a pole of tan) are errors at `where`.
inline double number_at(const GiNaC::ex& e, const GiNaC::exmap& values, const Location& where,
                        const std::string& what) {
  return guarded(where, what, [&] {
    const GiNaC::ex v = e.subs(values).evalf();
    return GiNaC::is_a<GiNaC::numeric>(v) && GiNaC::ex_to<GiNaC::numeric>(v).is_real()
               ? GiNaC::ex_to<GiNaC::numeric>(v).to_double()
               : NAN;
  });
}

}  // namespace kanedyn::symbolic
