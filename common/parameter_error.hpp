#pragma once
// A refused input: names the parameter, shows its value and says what is accepted. Every layer
// (contact law, impact solver, tables, scenes, the CLI) throws this one type; the CLI turns it into
// exit code 2.
#include <charconv>
#include <stdexcept>
#include <string>
#include <utility>

namespace stickslip {

class ParameterError : public std::invalid_argument {
 public:
  // A number outside its range: "parameter NAME = VALUE is out of range; allowed: RANGE".
  ParameterError(std::string name, double value, std::string allowed_range)
      : ParameterError(Kind::range, std::move(name), format(value), std::move(allowed_range)) {}
  // Any other refusal (a word not in a list, a missing file, a combination): "parameter NAME = VALUE
  // is not accepted; required: REQUIREMENT".
  ParameterError(std::string name, std::string value, std::string requirement)
      : ParameterError(Kind::requirement, std::move(name), std::move(value), std::move(requirement)) {}

  const std::string& name() const { return name_; }
  const std::string& value() const { return value_; }
  const std::string& requirement() const { return requirement_; }
  // The same refusal under the name the user typed (e.g. "law." + "mu" in a scene).
  ParameterError renamed(std::string name) const { return {kind_, std::move(name), value_, requirement_}; }

  // The shortest text that reads back as v (1e-09, not 1.0000000000000001e-09).
  static std::string format(double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
  }

 private:
  enum class Kind { range, requirement };
  ParameterError(Kind kind, std::string name, std::string value, std::string requirement)
      : std::invalid_argument("parameter " + name + " = " + value +
                              (kind == Kind::range ? " is out of range; allowed: " : " is not accepted; required: ") +
                              requirement),
        kind_(kind),
        name_(std::move(name)),
        value_(std::move(value)),
        requirement_(std::move(requirement)) {}
  Kind kind_;
  std::string name_, value_, requirement_;
};

}  // namespace stickslip
