#pragma once
// What every rockjoint tool shares: one error line and a non-zero exit on failure,
// --help/--version handling, unit-aware option values.
#include <boost/program_options.hpp>
#include <functional>
#include <map>
#include <string>

#include "model/units.hpp"

namespace rj::cli {

namespace po = boost::program_options;

// The option of a tool that sets each library parameter, by ParameterError::parameter(): the
// library says what is wrong, the tool which of its options to change.
using OptionNames = std::map<std::string, std::string>;

// Runs a tool body; any exception becomes "<tool>: error: <what>" on stderr and exit code 1
// (2 for command-line mistakes). A ParameterError of a parameter in `options` reads
// "<tool>: error: <option>: <what>".
int run(const char* tool, const std::function<int()>& body, const OptionNames& options = {});

// Parses argv (and, when --config FILE is given, an INI file) into vm. Handles --help
// (prints usage, returns false) and --version. Throws po::error on bad options.
bool parse(int argc, char** argv, const char* tool, const char* synopsis,
           po::options_description& options, po::positional_options_description* positional,
           po::variables_map& vm);

// Option value with a unit suffix converted to SI; throws naming the option on bad input.
double quantity(const po::variables_map& vm, const std::string& option, Dimension dim);

// Refuses an output file (the value of option) in a missing directory before any work is
// done, so that a long run never ends with half of its outputs written.
void require_output_dir(const po::variables_map& vm, const char* option);

// Progress and warnings go to stderr prefixed by the tool name.
void info(const char* tool, const std::string& message);

} // namespace rj::cli
