#pragma once
// A refused input: names the parameter, shows its value and says what is accepted. Every layer
// (contact law, impact solver, tables, scenes, the CLI) throws this one type; the CLI turns it into
// exit code 2.
#include <sstream>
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

  static std::string format(double v) {
    std::ostringstream s;
    s.precision(17);
    s << v;
    return s.str();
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
