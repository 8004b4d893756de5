// Keyword arguments into the CLI's requests (arguments.hpp).
#define PYBIND11_DETAILED_ERROR_MESSAGES  // a failed conversion names its types
#include "arguments.hpp"

#include <climits>

#include "common/parameter_error.hpp"

namespace stickslip::python {

std::optional<py::handle> Arguments::given(const char* name) {
  used_.insert(name);
  if (!args_.contains(name)) return std::nullopt;
  py::handle v = args_[name];
  if (v.is_none()) return std::nullopt;
  return v;
}

std::string Arguments::shown(py::handle value) const {
  std::string s = py::repr(value);
  return s.size() > 60 ? s.substr(0, 57) + "..." : s;
}

void Arguments::refuse(const char* name, py::handle value, const char* requirement) const {
  throw py::type_error(ParameterError(name, shown(value), requirement).what());
}

namespace {
// A real number: int, float, numpy scalars (anything with __float__), not bool, str or an array
// (a numpy array has __float__ too, for one element).
bool is_number(py::handle v) {
  return !py::isinstance<py::bool_>(v) && !py::isinstance<py::str>(v) && py::hasattr(v, "__float__") &&
         !py::hasattr(v, "__len__");
}
bool is_integer(py::handle v) { return !py::isinstance<py::bool_>(v) && py::hasattr(v, "__index__"); }
}  // namespace

bool Arguments::number(const char* name, double& field) {
  const auto v = given(name);
  if (!v) return false;
  if (!is_number(*v)) refuse(name, *v, "a real number");
  field = v->cast<double>();
  return true;
}

bool Arguments::optional_number(const char* name, std::optional<double>& field) {
  double x = 0.0;
  if (!number(name, x)) return false;
  field = x;
  return true;
}

bool Arguments::integer(const char* name, int& field) {
  const auto v = given(name);
  if (!v) return false;
  if (!is_integer(*v)) refuse(name, *v, "an integer");
  const long long x = v->cast<long long>();
  if (x < INT_MIN || x > INT_MAX) throw ParameterError(name, static_cast<double>(x), "an int");
  field = static_cast<int>(x);
  return true;
}

bool Arguments::flag(const char* name, bool& field) {
  const auto v = given(name);
  if (!v) return false;
  if (!py::isinstance<py::bool_>(*v)) refuse(name, *v, "True or False");
  field = v->cast<bool>();
  return true;
}

bool Arguments::word(const char* name, std::string& field) {
  const auto v = given(name);
  if (!v) return false;
  if (!py::isinstance<py::str>(*v)) refuse(name, *v, "a string");
  field = v->cast<std::string>();
  return true;
}

bool Arguments::numbers(const char* name, std::vector<double>& field) {
  const auto v = given(name);
  if (!v) return false;
  field.clear();
  if (is_number(*v)) {
    field.push_back(v->cast<double>());
    return true;
  }
  if (py::isinstance<py::str>(*v) || !py::hasattr(*v, "__iter__")) refuse(name, *v, "a real number or a list of them");
  for (py::handle x : py::iter(*v)) {
    if (!is_number(x)) refuse(name, *v, "a real number or a list of them");
    field.push_back(x.cast<double>());
  }
  return true;
}

bool Arguments::words(const char* name, std::vector<std::string>& field) {
  const auto v = given(name);
  if (!v) return false;
  field.clear();
  if (py::isinstance<py::str>(*v)) {
    field.push_back(v->cast<std::string>());
    return true;
  }
  if (!py::hasattr(*v, "__iter__")) refuse(name, *v, "a string or a list of them");
  for (py::handle x : py::iter(*v)) {
    if (!py::isinstance<py::str>(x)) refuse(name, *v, "a string or a list of them");
    field.push_back(x.cast<std::string>());
  }
  return true;
}

bool Arguments::named_numbers(const char* name, std::vector<std::pair<std::string, double>>& field) {
  const auto v = given(name);
  if (!v) return false;
  if (!py::isinstance<py::dict>(*v)) refuse(name, *v, "a dict of parameter names to real numbers");
  field.clear();
  for (auto item : py::reinterpret_borrow<py::dict>(*v)) {
    if (!py::isinstance<py::str>(item.first) || !is_number(item.second))
      refuse(name, *v, "a dict of parameter names to real numbers");
    field.emplace_back(item.first.cast<std::string>(), item.second.cast<double>());
  }
  return true;
}

bool Arguments::named_ranges(const char* name, std::vector<std::pair<std::string, std::pair<double, double>>>& field) {
  const auto v = given(name);
  if (!v) return false;
  const char* requirement = "a dict of parameter names to (lower, upper) pairs of real numbers";
  if (!py::isinstance<py::dict>(*v)) refuse(name, *v, requirement);
  field.clear();
  for (auto item : py::reinterpret_borrow<py::dict>(*v)) {
    if (!py::isinstance<py::str>(item.first) || py::isinstance<py::str>(item.second) ||
        !py::hasattr(item.second, "__len__") || py::len(item.second) != 2)
      refuse(name, *v, requirement);
    const auto pair = py::reinterpret_borrow<py::sequence>(item.second);
    if (!is_number(pair[0]) || !is_number(pair[1])) refuse(name, *v, requirement);
    field.emplace_back(item.first.cast<std::string>(), std::pair{pair[0].cast<double>(), pair[1].cast<double>()});
  }
  return true;
}

void Arguments::require_all_used() const {
  for (auto item : args_) {
    const std::string key = py::str(item.first);
    if (!used_.count(key)) {
      std::string known;
      for (const auto& u : used_) known += (known.empty() ? "" : ", ") + u;
      throw py::type_error(ParameterError(key, shown(item.second), "one of " + known).what());
    }
  }
}

}  // namespace stickslip::python
