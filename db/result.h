#pragma once
// Result<T>: a value or a DbError, the way db/ returns everything (no exception crosses a
// public header of db/). Result<void> (alias Status) is success or an error.
#include <cassert>
#include <utility>
#include <variant>

#include "db/db_error.h"

namespace demcal::db {

template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::in_place_index<0>, std::move(value)) {}  // NOLINT: implicit on purpose
  Result(DbError error) : v_(std::in_place_index<1>, std::move(error)) {}  // NOLINT

  bool ok() const noexcept { return v_.index() == 0; }
  explicit operator bool() const noexcept { return ok(); }

  // value() and error() may only be called on the matching side (asserted in debug builds).
  const T& value() const& { assert(ok()); return std::get<0>(v_); }
  T& value() & { assert(ok()); return std::get<0>(v_); }
  // By value, not T&&: `for (auto& x : store.f().value())` must not dangle.
  T value() && { assert(ok()); return std::get<0>(std::move(v_)); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const DbError& error() const& { assert(!ok()); return std::get<1>(v_); }

 private:
  std::variant<T, DbError> v_;
};

template <>
class [[nodiscard]] Result<void> {
 public:
  Result() = default;
  Result(DbError error) : error_(std::move(error)), ok_(false) {}  // NOLINT: implicit on purpose

  bool ok() const noexcept { return ok_; }
  explicit operator bool() const noexcept { return ok_; }
  const DbError& error() const& { assert(!ok_); return error_; }

 private:
  DbError error_;
  bool ok_ = true;
};

using Status = Result<void>;

}  // namespace demcal::db
