// A fold over an expression's DAG. Expressions that substitute definitions share subexpressions:
// 20 definitions each using the previous one twice make a tree of 2^20 paths, so a tree walk
// (recursion, GiNaC's has() or map()) is exponential where a walk of the distinct
// subexpressions is linear. Without recursion, so that depth is bounded by memory, not the stack.
#pragma once

#include <ginac/ginac.h>

#include <utility>
#include <vector>

namespace kanedyn::symbolic {

// value(e, done) for every distinct subexpression e of root, children before parents; `done` maps
// each subexpression already visited (all of e's operands among them) to its value.
template <class T, class Value>
T fold_dag(const GiNaC::ex& root, Value&& value) {
  GiNaC::exhashmap<T> done;
  std::vector<std::pair<GiNaC::ex, bool>> todo{{root, false}};
  while (!todo.empty()) {
    auto& [e, operands_pushed] = todo.back();
    if (done.count(e)) {
      todo.pop_back();
      continue;
    }
    const GiNaC::ex node = e;  // todo may reallocate below
    if (!operands_pushed) {
      operands_pushed = true;
      for (std::size_t i = 0; i < node.nops(); ++i)
        if (!done.count(node.op(i))) todo.emplace_back(node.op(i), false);
      continue;
    }
    todo.pop_back();
    done.emplace(node, value(node, std::as_const(done)));
  }
  return done.at(root);
}

}  // namespace kanedyn::symbolic
