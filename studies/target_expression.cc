#include "studies/target_expression.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>

namespace demcal::studies {
namespace {

bool is_name_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0 || c == '_'; }
bool is_name_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; }

// Recursive descent over
//   expr    := term (('+' | '-') term)*
//   term    := unary (('*' | '/') unary)*
//   unary   := '-' unary | primary
//   primary := number | name ['@' name] | '(' expr ')'
// emitting reverse Polish instructions.
class Parser {
 public:
  Parser(std::string_view text, std::vector<TargetExpression::Instruction>& program, std::vector<ResultRef>& refs)
      : text_(text), program_(program), refs_(refs) {}

  bool run(std::string* error) {
    skip_space();
    if (pos_ == text_.size()) return fail("the expression is empty", error);
    if (!expr(error)) return false;
    skip_space();
    if (pos_ != text_.size()) return fail("unexpected '" + std::string(1, text_[pos_]) + "'", error);
    return true;
  }

 private:
  using Op = TargetExpression::Op;

  bool fail(const std::string& what, std::string* error) const {
    if (error != nullptr && error->empty()) *error = "at " + std::to_string(pos_ + 1) + ": " + what;
    return false;
  }
  void skip_space() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_])) != 0) ++pos_;
  }
  bool peek(char c) {
    skip_space();
    return pos_ < text_.size() && text_[pos_] == c;
  }
  void emit(Op op) { program_.push_back({op, 0.0, 0}); }

  bool expr(std::string* error) {
    if (!term(error)) return false;
    while (peek('+') || peek('-')) {
      const Op op = text_[pos_++] == '+' ? Op::kAdd : Op::kSubtract;
      if (!term(error)) return false;
      emit(op);
    }
    return true;
  }
  bool term(std::string* error) {
    if (!unary(error)) return false;
    while (peek('*') || peek('/')) {
      const Op op = text_[pos_++] == '*' ? Op::kMultiply : Op::kDivide;
      if (!unary(error)) return false;
      emit(op);
    }
    return true;
  }
  // Parentheses and unary minus nest; a bound keeps the recursion (and the evaluation stack,
  // which holds at most one value per level plus one) small whatever the text.
  static constexpr int kMaxNesting = 24;
  bool deeper(std::string* error) {
    if (++depth_ > kMaxNesting) {
      --pos_;  // at the '(' or '-' that went one level too deep
      return fail("nested more than " + std::to_string(kMaxNesting) + " deep", error);
    }
    return true;
  }
  bool unary(std::string* error) {
    if (peek('-')) {
      ++pos_;
      if (!deeper(error) || !unary(error)) return false;
      --depth_;
      emit(Op::kNegate);
      return true;
    }
    return primary(error);
  }
  bool primary(std::string* error) {
    skip_space();
    if (pos_ == text_.size()) return fail("expected a result name, a number or '(', got the end", error);
    const char c = text_[pos_];
    if (c == '(') {
      ++pos_;
      if (!deeper(error) || !expr(error)) return false;
      if (!peek(')')) return fail("expected ')'", error);
      ++pos_;
      --depth_;
      return true;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) != 0 || c == '.') return number(error);
    if (is_name_start(c)) return reference(error);
    return fail("expected a result name, a number or '(', got '" + std::string(1, c) + "'", error);
  }
  bool number(std::string* error) {
    double v = 0;
    const char* begin = text_.data() + pos_;
    const auto [end, ec] = std::from_chars(begin, text_.data() + text_.size(), v);
    if (ec != std::errc() || !std::isfinite(v)) return fail("not a finite number", error);
    pos_ += static_cast<std::size_t>(end - begin);
    program_.push_back({Op::kNumber, v, 0});
    return true;
  }
  std::string name() {
    const std::size_t start = pos_;
    while (pos_ < text_.size() && is_name_char(text_[pos_])) ++pos_;
    return std::string(text_.substr(start, pos_ - start));
  }
  bool reference(std::string* error) {
    ResultRef ref{name(), ""};
    if (pos_ < text_.size() && text_[pos_] == '@') {
      ++pos_;
      if (pos_ == text_.size() || !is_name_start(text_[pos_])) return fail("expected an experiment name after '@'", error);
      ref.experiment = name();
    }
    std::size_t index = 0;
    while (index < refs_.size() && !(refs_[index] == ref)) ++index;
    if (index == refs_.size()) refs_.push_back(ref);
    program_.push_back({Op::kRef, 0.0, index});
    return true;
  }

  std::string_view text_;
  std::size_t pos_ = 0;
  int depth_ = 0;
  std::vector<TargetExpression::Instruction>& program_;
  std::vector<ResultRef>& refs_;
};

// Adds the symbols of one side of a unit ("kg K", "m^2") to powers with the given sign.
bool add_symbols(std::string_view side, int sign, UnitPowers& powers) {
  std::size_t i = 0;
  while (i < side.size()) {
    while (i < side.size() && (side[i] == ' ' || side[i] == '*' || side[i] == '(' || side[i] == ')')) ++i;
    if (i == side.size()) break;
    const std::size_t start = i;
    while (i < side.size() && side[i] != ' ' && side[i] != '*' && side[i] != '^' && side[i] != ')' && side[i] != '(') ++i;
    const std::string symbol(side.substr(start, i - start));
    int power = 1;
    if (i < side.size() && side[i] == '^') {
      ++i;
      const auto [end, ec] = std::from_chars(side.data() + i, side.data() + side.size(), power);
      if (ec != std::errc()) return false;
      i = static_cast<std::size_t>(end - side.data());
    }
    if (symbol == "1") continue;
    for (char c : symbol) {
      if (std::isalpha(static_cast<unsigned char>(c)) == 0) return false;
    }
    powers[symbol] += sign * power;
    if (powers[symbol] == 0) powers.erase(symbol);
  }
  return true;
}

}  // namespace

std::optional<TargetExpression> TargetExpression::parse(std::string_view text, std::string* error) {
  TargetExpression e;
  std::string why;
  Parser parser(text, e.program_, e.refs_);
  if (!parser.run(&why)) {
    if (error != nullptr) *error = why;
    return std::nullopt;
  }
  return e;
}

bool TargetExpression::is_single_result() const noexcept {
  return program_.size() == 1 && program_[0].op == Op::kRef && refs_.at(0).experiment.empty();
}

std::optional<std::string> TargetExpression::unit(const std::vector<std::string>& ref_units, std::string* error) const {
  std::vector<UnitPowers> stack;
  for (const Instruction& in : program_) {
    switch (in.op) {
      case Op::kNumber: stack.emplace_back(); break;
      case Op::kRef: {
        auto p = parse_unit_powers(ref_units.at(in.ref));
        if (!p) {
          if (error != nullptr) *error = "cannot read the unit '" + ref_units.at(in.ref) + "' of " + refs_.at(in.ref).result;
          return std::nullopt;
        }
        stack.push_back(std::move(*p));
        break;
      }
      case Op::kNegate: break;
      case Op::kAdd:
      case Op::kSubtract: {
        const UnitPowers b = stack.back();
        stack.pop_back();
        if (stack.back() != b) {
          if (error != nullptr) {
            auto show = [](const UnitPowers& u) { return u.empty() ? std::string("1") : format_unit_powers(u); };
            *error = std::string("a ") + (in.op == Op::kAdd ? "sum" : "difference") + " of unequal units: " +
                     show(stack.back()) + (in.op == Op::kAdd ? " + " : " - ") + show(b);
          }
          return std::nullopt;
        }
        break;
      }
      case Op::kMultiply:
      case Op::kDivide: {
        const UnitPowers b = stack.back();
        stack.pop_back();
        for (const auto& [symbol, power] : b) {
          stack.back()[symbol] += in.op == Op::kMultiply ? power : -power;
          if (stack.back()[symbol] == 0) stack.back().erase(symbol);
        }
        break;
      }
    }
  }
  if (is_single_result()) return ref_units.at(0);  // the declared spelling
  return format_unit_powers(stack.back());
}

double TargetExpression::evaluate(const std::vector<double>& ref_values) const {
  double stack[64];
  std::size_t top = 0;
  for (const Instruction& in : program_) {
    if (top + 1 >= 64) return std::numeric_limits<double>::quiet_NaN();
    switch (in.op) {
      case Op::kNumber: stack[top++] = in.number; break;
      case Op::kRef: stack[top++] = ref_values.at(in.ref); break;
      case Op::kNegate: stack[top - 1] = -stack[top - 1]; break;
      case Op::kAdd: --top, stack[top - 1] += stack[top]; break;
      case Op::kSubtract: --top, stack[top - 1] -= stack[top]; break;
      case Op::kMultiply: --top, stack[top - 1] *= stack[top]; break;
      case Op::kDivide:
        --top;
        stack[top - 1] = stack[top] == 0 ? std::numeric_limits<double>::quiet_NaN() : stack[top - 1] / stack[top];
        break;
    }
  }
  return stack[0];
}

std::optional<UnitPowers> parse_unit_powers(std::string_view unit) {
  UnitPowers powers;
  const std::size_t slash = unit.find('/');
  if (!add_symbols(unit.substr(0, slash), +1, powers)) return std::nullopt;
  for (std::size_t from = slash; from != std::string_view::npos;) {
    const std::size_t next = unit.find('/', from + 1);
    if (!add_symbols(unit.substr(from + 1, next == std::string_view::npos ? std::string_view::npos : next - from - 1), -1,
                     powers)) {
      return std::nullopt;
    }
    from = next;
  }
  return powers;
}

std::string format_unit_powers(const UnitPowers& powers) {
  std::string up, down;
  int down_count = 0;
  for (const auto& [symbol, power] : powers) {
    std::string& side = power > 0 ? up : down;
    if (!side.empty()) side += ' ';
    side += symbol;
    if (std::abs(power) != 1) side += "^" + std::to_string(std::abs(power));
    if (power < 0) ++down_count;
  }
  if (down.empty()) return up;
  if (up.empty()) up = "1";
  return up + "/" + (down_count > 1 ? "(" + down + ")" : down);
}

}  // namespace demcal::studies
