#pragma once
// The studies library's one error type and its Result. A refused study file is ONE message
// that names the file, the JSON path of the offending value and the rule it breaks:
//   "bad.json: sweep.grid.max_strain[2]: 1.5 is above the maximum 0.5 of max_strain"
//   "bad.json:3:14: scenario: JSON syntax error ..."   (JSON the parser refuses carries the line
//   and column too, and the path where it is known)
// No exception leaves this library: nlohmann-json's are caught where they are thrown.
#include <cstddef>
#include <string>
#include <utility>
#include <variant>

namespace demcal::studies {

struct StudyError {
  std::string file;       // the name the caller gave for the text (usually its path)
  std::string json_path;  // "sweep.grid.max_strain[2]"; empty for whole-document errors
  std::string rule;       // "1.5 is above the maximum 0.5 of max_strain"
  std::size_t line = 0;   // 1-based, only for JSON that the parser refuses (0: not applicable)
  std::size_t column = 0; // 1-based, in bytes, only with line

  // "file[:line:column]: [json_path: ]rule"
  [[nodiscard]] std::string message() const;
};

// A value or the StudyError that prevented it (std::expected is C++23).
template <class T>
class Result {
 public:
  Result(T value) : v_(std::in_place_index<0>, std::move(value)) {}             // NOLINT: implicit on purpose
  Result(StudyError error) : v_(std::in_place_index<1>, std::move(error)) {}    // NOLINT
  [[nodiscard]] bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }
  // Precondition for value(), *, ->: ok(). For error(): !ok().
  [[nodiscard]] T& value() & { return std::get<0>(v_); }
  [[nodiscard]] const T& value() const& { return std::get<0>(v_); }
  [[nodiscard]] T&& value() && { return std::get<0>(std::move(v_)); }
  [[nodiscard]] const StudyError& error() const { return std::get<1>(v_); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

 private:
  std::variant<T, StudyError> v_;
};

}  // namespace demcal::studies
