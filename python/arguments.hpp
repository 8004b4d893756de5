#pragma once
// The keyword arguments of one call, read by name into the CLI's request: a value of the wrong
// type is a TypeError naming the parameter (in the words of contact::ParameterError), an argument
// no field reads is refused by name, an argument not given keeps the CLI's default.
#include <pybind11/pybind11.h>

#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace stickslip::python {

namespace py = pybind11;

class Arguments {
 public:
  explicit Arguments(py::dict args) : args_(std::move(args)) {}

  // Each reads `name` into `field` if given (true) and leaves it as it is otherwise (false).
  bool number(const char* name, double& field);
  bool optional_number(const char* name, std::optional<double>& field);
  bool integer(const char* name, int& field);
  bool flag(const char* name, bool& field);
  bool word(const char* name, std::string& field);
  // A list (or any iterable, numpy arrays included) or a single value, taken as a list of one.
  bool numbers(const char* name, std::vector<double>& field);
  bool words(const char* name, std::vector<std::string>& field);
  // A dict of names to numbers ({"e_n": 0.98}), or to (lower, upper) pairs ({"kappa": (0.5, 1)}).
  bool named_numbers(const char* name, std::vector<std::pair<std::string, double>>& field);
  bool named_ranges(const char* name, std::vector<std::pair<std::string, std::pair<double, double>>>& field);

  // Throws TypeError naming the first argument no field read.
  void require_all_used() const;

 private:
  std::optional<py::handle> given(const char* name);
  std::string shown(py::handle value) const;  // repr(value), shortened
  [[noreturn]] void refuse(const char* name, py::handle value, const char* requirement) const;

  py::dict args_;
  std::set<std::string> used_;
};

}  // namespace stickslip::python
