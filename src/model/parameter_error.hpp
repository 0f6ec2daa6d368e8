#pragma once
// A bad value of one named parameter of a procedure. The message says what is wrong in the
// domain's words; parameter() names the field that holds the value (SyntheticSpec::resolution
// is "resolution"), so that a tool can say which of its options set it. The library never
// names a command-line option: the same procedures run from C++ and from other tools.
#include <stdexcept>
#include <string>

namespace rj {

class ParameterError : public std::invalid_argument {
public:
  ParameterError(std::string parameter, const std::string& problem)
      : std::invalid_argument(problem), parameter_(std::move(parameter)) {}
  const std::string& parameter() const { return parameter_; }

private:
  std::string parameter_;
};

} // namespace rj
