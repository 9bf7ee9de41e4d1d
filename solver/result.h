#pragma once
// Result<T, E>: a value or the error that prevented it, the way solver/ returns everything
// that produces a value and may fail (std::expected is C++23; GCC 12 does not offer it in
// C++20 mode). No exception leaves solver/'s headers.
//
// Two shapes, one job each:
//   Result<T, E>      a value, or why there is none: Simulation::create and resume, add_body
//                     (the body's index), the mesh makers (mesh.h), make_inflated_packing,
//                     SurfaceHeat::create, resolve_parameters, Scenario::run;
//   std::optional<E>  a check, or an action with no value to give back: nullopt when it passes
//                     (validate(), set_surface_heat, save_checkpoint, Scenario::check). A
//                     Result<void, E> would say the same at more length, so there is none.
// E is one of three error types, one per kind of failure: ParameterError (input refused
// before a run, parameter_error.h), CheckpointError (a checkpoint that cannot be written or
// read back, checkpoint_error.h) and ScenarioError (why a scenario run gave no result:
// refused, diverged, cancelled, internal; scenarios/scenario.h).
#include <cassert>
#include <type_traits>
#include <utility>
#include <variant>

namespace demcal::solver {

template <class T, class E>
class [[nodiscard]] Result {
  static_assert(!std::is_same_v<T, E>, "a value and its error must be told apart by type");

 public:
  Result(T value) : v_(std::in_place_index<0>, std::move(value)) {}  // NOLINT: implicit on purpose
  Result(E error) : v_(std::in_place_index<1>, std::move(error)) {}  // NOLINT

  [[nodiscard]] bool ok() const noexcept { return v_.index() == 0; }
  explicit operator bool() const noexcept { return ok(); }

  // value(), * and -> only when ok(); error() only when !ok() (asserted in debug builds).
  [[nodiscard]] T& value() & { assert(ok()); return std::get<0>(v_); }
  [[nodiscard]] const T& value() const& { assert(ok()); return std::get<0>(v_); }
  // By value, not T&&: `for (auto& x : f().value())` must not dangle.
  [[nodiscard]] T value() && { assert(ok()); return std::get<0>(std::move(v_)); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  [[nodiscard]] const E& error() const& { assert(!ok()); return std::get<1>(v_); }
  [[nodiscard]] E error() && { assert(!ok()); return std::get<1>(std::move(v_)); }

 private:
  std::variant<T, E> v_;
};

}  // namespace demcal::solver
