#include "studies/json_failure.h"

#include <algorithm>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

namespace demcal::studies {
namespace {

using Json = nlohmann::ordered_json;

// nlohmann's messages start "[json.exception.parse_error.101] parse error at line 4, column
// 39: syntax error ..." or "[json.exception.out_of_range.406] number overflow ...": the
// StudyError carries the position itself, so only the rule after the prefix is kept.
std::string rule_of(const std::string& what) {
  if (const std::size_t syntax = what.find("syntax error"); syntax != std::string::npos) return what.substr(syntax);
  if (const std::size_t end = what.find("] "); what.starts_with("[json.exception") && end != std::string::npos) {
    return what.substr(end + 2);
  }
  return what;
}

// The path into a pathological nesting ("[[[[..." over megabytes) or under a huge key would
// make the one-line message as long as the file: its tail, where the failure is, is kept.
constexpr std::size_t kMaxPathBytes = 160;

std::string shortened(const std::string& path) {
  if (path.size() <= kMaxPathBytes) return path;
  return "..." + path.substr(path.size() - (kMaxPathBytes - 3));
}

bool is_number_byte(char c) {
  return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == 'e' || c == 'E';
}

// Accepts every event and remembers, for each open object or list, the key or the count of
// elements read so far; parse_error records where and why reading stopped.
class Locator final : public nlohmann::json_sax<Json> {
 public:
  struct Failure {
    std::size_t byte;  // nlohmann's position: the number of bytes read, the offending one included
    std::string rule;
    std::string json_path;
    bool number;  // a number that did not fit (the value itself is the offence)
  };
  std::optional<Failure> failure;

  bool null() override { return value_done(); }
  bool boolean(bool /*val*/) override { return value_done(); }
  bool number_integer(number_integer_t /*val*/) override { return value_done(); }
  bool number_unsigned(number_unsigned_t /*val*/) override { return value_done(); }
  bool number_float(number_float_t /*val*/, const string_t& /*s*/) override { return value_done(); }
  bool string(string_t& /*val*/) override { return value_done(); }
  bool binary(binary_t& /*val*/) override { return value_done(); }
  bool start_object(std::size_t /*elements*/) override {
    stack_.push_back(Frame{true, {}, false, 0});
    return true;
  }
  bool key(string_t& val) override {
    stack_.back().key = val;
    stack_.back().has_key = true;
    return true;
  }
  bool end_object() override { return end_container(); }
  bool start_array(std::size_t /*elements*/) override {
    stack_.push_back(Frame{false, {}, false, 0});
    return true;
  }
  bool end_array() override { return end_container(); }
  bool parse_error(std::size_t position, const std::string& /*last_token*/,
                   const nlohmann::detail::exception& ex) override {
    // out_of_range.406 is the only non-parse_error nlohmann's parser reports: the number
    // was read whole and is the value at the current position.
    const bool number = ex.id == 406;
    failure = Failure{position, rule_of(ex.what()), path(number), number};
    return false;
  }

 private:
  struct Frame {
    bool object;
    std::string key;    // objects: the last key read
    bool has_key;       // objects: its value is being read
    std::size_t count;  // lists: the elements read so far
  };

  bool value_done() {
    if (!stack_.empty()) {
      Frame& top = stack_.back();
      if (top.object) {
        top.has_key = false;
      } else {
        ++top.count;
      }
    }
    return true;
  }

  bool end_container() {
    if (!stack_.empty()) stack_.pop_back();
    return value_done();
  }

  // Every enclosing container names the element being read in it; the innermost one does
  // too where that element is known: an object's key once read, a list's next element only
  // when it is the offending number (a syntax error in a list is the list's).
  std::string path(bool number) const {
    std::string p;
    for (std::size_t i = 0; i < stack_.size(); ++i) {
      const Frame& f = stack_[i];
      const bool innermost = i + 1 == stack_.size();
      if (f.object) {
        if (f.has_key) p = child(p, f.key);
      } else if (!innermost || number) {
        p = element(p, f.count);
      }
    }
    return p;
  }

  std::vector<Frame> stack_;
};

}  // namespace

std::string child(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string element(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

StudyError json_failure(std::string_view text, const std::string& file, const std::string& fallback_rule) {
  Locator locator;
  Json::sax_parse(text.begin(), text.end(), &locator);
  if (!locator.failure) return StudyError{file, "", "JSON " + rule_of(fallback_rule), 0, 0};
  const Locator::Failure& f = *locator.failure;
  // The offending byte's 0-based offset (the text's size at its end: "5:1" after a last
  // newline); a number is reported where it starts.
  std::size_t at = std::min<std::size_t>(f.byte == 0 ? 0 : f.byte - 1, text.size());
  if (f.number) {
    while (at > 0 && is_number_byte(text[at - 1])) --at;
  }
  std::size_t line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < at; ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  return StudyError{file, shortened(f.json_path), "JSON " + f.rule, line, at - line_start + 1};
}

}  // namespace demcal::studies
