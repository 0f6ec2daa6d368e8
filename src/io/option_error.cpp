#include "io/option_error.hpp"

namespace rj {

namespace po = boost::program_options;

std::string option_error_message(const po::error& e) {
  const auto* named = dynamic_cast<const po::error_with_option_name*>(&e);
  if (!named) return e.what(); // a fixed message, with nothing substituted
  std::string name = "'";      // in steps: g++ 12 warns falsely (-Wrestrict) on "'" + string
  name += named->get_option_name();
  name += '\'';
  if (dynamic_cast<const po::unknown_option*>(&e)) return "unrecognised option " + name;
  if (dynamic_cast<const po::multiple_occurrences*>(&e))
    return "option " + name + " given more than once";
  if (dynamic_cast<const po::multiple_values*>(&e)) return "option " + name + " takes one value";
  if (dynamic_cast<const po::required_option*>(&e)) return "option " + name + " is required";
  if (dynamic_cast<const po::ambiguous_option*>(&e)) return "option " + name + " is ambiguous";
  if (dynamic_cast<const po::invalid_config_file_syntax*>(&e))
    return "a line that is neither 'key = value', a [section] nor a # comment";
  if (const auto* s = dynamic_cast<const po::invalid_syntax*>(&e)) {
    switch (s->kind()) {
    case po::invalid_syntax::missing_parameter:
      return "option " + name + " needs a value";
    case po::invalid_syntax::extra_parameter:
      return "option " + name + " takes no value";
    default:
      return "malformed option " + name;
    }
  }
  if (const auto* v = dynamic_cast<const po::validation_error*>(&e)) {
    switch (v->kind()) {
    case po::validation_error::multiple_values_not_allowed:
      return "option " + name + " takes one value";
    case po::validation_error::at_least_one_value_required:
      return "option " + name + " needs a value";
    default:
      return "invalid value for option " + name;
    }
  }
  return "invalid option " + name;
}

} // namespace rj
