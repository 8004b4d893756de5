#pragma once
// Every number of a JSON text checked as written (common/number_text.hpp): nlohmann's parser turns
// 1e-400 into 0 without a word (1e400 it refuses, as "number overflow"). A SAX pass before the parse
// sees each number's text and names it by its dotted path, as --set spells keys (law.mu,
// stages.0.duration).
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/number_text.hpp"

namespace stickslip {

class JsonNumberCheck : public nlohmann::json_sax<nlohmann::json> {
 public:
  using json = nlohmann::json;
  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t v, const string_t& text) override {
    value();
    require_representable(path(), text, v);
    return true;
  }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return open(-1); }
  bool key(string_t& k) override {
    keys_.back() = k;
    return true;
  }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(0); }
  bool end_array() override { return close(); }
  // A number beyond a double (nlohmann's out_of_range 406) is refused by its path; any other malformed
  // text is left to the parse that follows, which reports it as it always did.
  bool parse_error(std::size_t, const std::string& token, const nlohmann::detail::exception& e) override {
    if (e.id == 406) {
      value();
      require_representable(path(), token, std::numeric_limits<double>::infinity());
    }
    return false;
  }

 private:
  // An array element takes its index as its key.
  bool value() {
    if (!next_index_.empty() && next_index_.back() >= 0) keys_.back() = std::to_string(next_index_.back()++);
    return true;
  }
  bool open(long first_index) {
    value();
    keys_.emplace_back();
    next_index_.push_back(first_index);
    return true;
  }
  bool close() {
    keys_.pop_back();
    next_index_.pop_back();
    return true;
  }
  std::string path() const {
    std::string p;
    for (const auto& k : keys_) p += (p.empty() ? "" : ".") + k;
    return p.empty() ? "number" : p;
  }
  std::vector<std::string> keys_;
  std::vector<long> next_index_;  // per open container: the next element's index, −1 in an object
};

// Throws ParameterError naming (by its dotted path) the first number of `text` that underflows or
// overflows a double. Returns without a word on a malformed text.
inline void check_json_numbers(const std::string& text) {
  JsonNumberCheck check;
  nlohmann::json::sax_parse(text, &check, nlohmann::json::input_format_t::json, true, /*ignore_comments=*/true);
}

}  // namespace stickslip
