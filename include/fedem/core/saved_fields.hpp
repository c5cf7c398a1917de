#pragma once
/// One list of fields per saved state. A record that checkpoints carry lists its members once,
/// beside its declaration,
///
///   template <class F> static constexpr void saved_fields(F&& f) {
///     f("point", &Wall::point);
///     f(kNotSaved, &Wall::name);  // set from the case on reading
///   }
///
/// and a solver lists its state's fields with the solver member each one is taken from,
///
///   template <class F> static constexpr void state_fields(F&& f) {
///     f("time", &SolverState::time, &Solver::time_);
///     f("fixed_time_step", &SolverState::fixed_time_step, computed(get, set));
///   }
///
/// Saving (save_fields), restoring (restore_fields) and the checkpoint files walk these lists, so
/// a new member is saved everywhere once it is listed; lists_every_member<T>() (asserted beside
/// each record) fails to compile while a member of T is missing from its list.
#include <cstddef>
#include <type_traits>
#include <utility>

namespace fedem {

/// The name of a listed member that is not saved (it is rebuilt or comes from the case).
struct NotSaved {};
inline constexpr NotSaved kNotSaved{};
/// Whether a list entry of name type N is saved (visitors: `if constexpr (is_saved<decltype(name)>)`).
template <class N>
inline constexpr bool is_saved = !std::is_same_v<std::remove_cvref_t<N>, NotSaved>;

/// A state field the solver keeps in another form: save(solver) gives the saved value,
/// restore(solver, value) puts it back.
template <class Save, class Restore>
struct Computed {
  Save save;
  Restore restore;
};
template <class Save, class Restore>
constexpr Computed<Save, Restore> computed(Save save, Restore restore) {
  return {save, restore};
}

/// A state field the solver saves through save(solver) and that its restore_state rebuilds
/// itself from the restored state (after the listed fields are in place).
template <class Save>
struct Rebuilt {
  Save save;
};
template <class Save>
constexpr Rebuilt<Save> rebuilt(Save save) {
  return {save};
}

namespace detail {

/// Converts to any member type: T{AnyMember{}, ...} compiles for as many initialisers as the
/// aggregate T has members (each initialises one member: none is an array or a base class).
struct AnyMember {
  template <class T>
  operator T() const;  // declared only: used in unevaluated contexts
};

template <class T, std::size_t N, class... A>
constexpr std::size_t count_members() {
  if constexpr (N < 64 && requires { T{A{}..., AnyMember{}}; })
    return count_members<T, N + 1, A..., AnyMember>();
  else
    return N;
}

template <class Member, class Solver>
decltype(auto) saved_value(const Solver& solver, const Member& m) {
  if constexpr (std::is_member_object_pointer_v<Member>)
    return (solver.*m);
  else
    return m.save(solver);
}

template <class Member, class Solver, class Value>
void restore_value(Solver& solver, const Member& m, const Value& v) {
  if constexpr (std::is_member_object_pointer_v<Member>)
    solver.*m = v;
  else if constexpr (requires { m.restore(solver, v); })
    m.restore(solver, v);
  // Rebuilt: the solver's restore_state takes it from the state itself.
}

}  // namespace detail

/// Number of members of the aggregate T.
template <class T>
constexpr std::size_t member_count() {
  static_assert(std::is_aggregate_v<T>, "a saved record is an aggregate");
  return detail::count_members<T, 0>();
}

/// Number of entries in T::saved_fields.
template <class T>
constexpr std::size_t listed_count() {
  std::size_t n = 0;
  T::saved_fields([&n](auto, auto) { ++n; });
  return n;
}

/// Number of entries in Solver::state_fields.
template <class Solver>
constexpr std::size_t listed_state_count() {
  std::size_t n = 0;
  Solver::state_fields([&n](const char*, auto, const auto&) { ++n; });
  return n;
}

/// T::saved_fields lists every member of T.
template <class T>
constexpr bool lists_every_member() {
  return member_count<T>() == listed_count<T>();
}

/// Solver::state_fields lists every member of State.
template <class Solver, class State>
constexpr bool lists_every_state_member() {
  return member_count<State>() == listed_state_count<Solver>();
}

/// state.field = the solver's value, for every field of Solver::state_fields.
template <class Solver, class State>
void save_fields(const Solver& solver, State& state) {
  Solver::state_fields([&](const char*, auto field, const auto& member) { state.*field = detail::saved_value(solver, member); });
}

/// The solver's value = state.field, for every field of Solver::state_fields (a rebuilt field is
/// left to the caller).
template <class Solver, class State>
void restore_fields(Solver& solver, const State& state) {
  Solver::state_fields([&](const char*, auto field, const auto& member) { detail::restore_value(solver, member, state.*field); });
}

}  // namespace fedem
