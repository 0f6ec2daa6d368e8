#pragma once
// The message of a Boost.ProgramOptions error, made without its what(): Boost 1.74 fills its
// message templates by replacing placeholders ("%canonical_option%", "%value%", ...) until none
// is left, so an option name or a value that holds the placeholder's own text (a typo, a file
// from elsewhere; found by fuzzing the material file) makes what() loop forever.
#include <boost/program_options/errors.hpp>
#include <string>

namespace rj {

std::string option_error_message(const boost::program_options::error& e);

} // namespace rj
