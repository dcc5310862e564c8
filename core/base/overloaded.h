// A visitor of one lambda per alternative for std::visit (docs/ARCHITECTURE.md, Where to add
// things: an obstacle kind): a variant that gains an alternative then fails to compile at every
// visit that lacks its overload.
//   std::visit(Overloaded{[](const A& a) { ... }, [](const B& b) { ... }}, value);
#pragma once

namespace tendril {

template <class... Fs>
struct Overloaded : Fs... {
  using Fs::operator()...;
};
template <class... Fs>
Overloaded(Fs...) -> Overloaded<Fs...>;

}  // namespace tendril
