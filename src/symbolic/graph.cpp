#include "kanedyn/symbolic/graph.hpp"

#include "kanedyn/error.hpp"
#include "kanedyn/symbolic/dag.hpp"
#include "kanedyn/symbolic/real.hpp"

namespace kanedyn::symbolic {

namespace {
// Direct symbol leaves of e (not looking inside intermediates).
void collect_symbols(const GiNaC::ex& e, GiNaC::exset& out) {
  if (GiNaC::is_a<GiNaC::symbol>(e)) {
    out.insert(e);
    return;
  }
  for (std::size_t i = 0; i < e.nops(); ++i) collect_symbols(e.op(i), out);
}
}  // namespace

const Graph::Definition* Graph::find(const GiNaC::ex& symbol) const {
  auto it = index_.find(symbol);
  if (it == index_.end()) return nullptr;
  return &defs_[GiNaC::ex_to<GiNaC::numeric>(it->second).to_int()];
}

GiNaC::exset Graph::base_symbols(const GiNaC::ex& e) const {
  GiNaC::exset direct, base;
  collect_symbols(e, direct);
  for (const auto& s : direct) {
    if (const Definition* d = find(s)) base.insert(d->depends.begin(), d->depends.end());
    else base.insert(s);
  }
  return base;
}

GiNaC::ex Graph::name(const GiNaC::ex& e, const std::string& hint) {
  if (GiNaC::is_a<GiNaC::numeric>(e) || GiNaC::is_a<GiNaC::symbol>(e) || GiNaC::is_a<GiNaC::constant>(e)) return e;
  GiNaC::symbol s(hint + "_" + std::to_string(defs_.size()));
  index_[s] = static_cast<int>(defs_.size());
  defs_.push_back(Definition{s, e, base_symbols(e)});
  diff_memo_.emplace_back();
  return s;
}

GiNaC::ex without_conjugates(const GiNaC::ex& root) {
  using Done = GiNaC::exhashmap<GiNaC::ex>;
  struct Replaced : GiNaC::map_function {
    const Done& by;
    explicit Replaced(const Done& b) : by(b) {}
    GiNaC::ex operator()(const GiNaC::ex& operand) override { return by.at(operand); }
  };
  return fold_dag<GiNaC::ex>(root, [](const GiNaC::ex& e, const Done& done) -> GiNaC::ex {
    if (GiNaC::is_the_function<GiNaC::conjugate_function_SERIAL>(e)) return done.at(e.op(0));
    for (std::size_t i = 0; i < e.nops(); ++i)
      if (!done.at(e.op(i)).is_equal(e.op(i))) {
        Replaced replaced(done);
        return e.map(replaced);
      }
    return e;
  });
}

GiNaC::ex real_derivative(const GiNaC::ex& e, const GiNaC::symbol& x) { return without_conjugates(e.diff(x)); }

bool Graph::depends_on(const GiNaC::ex& e, const GiNaC::symbol& x) const { return base_symbols(e).count(x) > 0; }

GiNaC::ex Graph::diff(const GiNaC::ex& e, const GiNaC::symbol& x) {
  GiNaC::ex result = real_derivative(e, x);  // intermediates held fixed
  GiNaC::exset direct;
  collect_symbols(e, direct);
  for (const auto& s : direct) {
    auto it = index_.find(s);
    if (it == index_.end()) continue;
    std::size_t k = GiNaC::ex_to<GiNaC::numeric>(it->second).to_int();
    if (!defs_[k].depends.count(x)) continue;
    auto memo = diff_memo_[k].find(x);
    GiNaC::ex ds;
    if (memo != diff_memo_[k].end()) {
      ds = memo->second;
    } else {
      // Copy: defs_ may grow (and reallocate) while the derivative is being named.
      GiNaC::ex value = defs_[k].value;
      ds = name(diff(value, x), "d" + GiNaC::ex_to<GiNaC::symbol>(defs_[k].symbol).get_name());
      diff_memo_[k][x] = ds;
    }
    result += real_derivative(e, GiNaC::ex_to<GiNaC::symbol>(s)) * ds;
  }
  return result;
}

GiNaC::ex Graph::inline_all(const GiNaC::ex& e) const {
  GiNaC::exset direct;
  collect_symbols(e, direct);
  GiNaC::exmap subs;
  for (const auto& s : direct) {
    const Definition* d = find(s);
    if (!d) continue;
    auto memo = inline_memo_.find(s);
    if (memo == inline_memo_.end()) memo = inline_memo_.emplace(s, inline_all(d->value)).first;
    subs[s] = memo->second;
  }
  return subs.empty() ? e : e.subs(subs, GiNaC::subs_options::no_pattern);
}

}  // namespace kanedyn::symbolic
