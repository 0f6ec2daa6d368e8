#include "common/cli.hpp"

#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "common/ranks.hpp"
#include "io/option_error.hpp"
#include "model/parameter_error.hpp"

namespace rj::cli {

int run(const char* tool, const std::function<int()>& body, const OptionNames& options) {
  try {
    return body();
  } catch (const po::error& e) {
    std::cerr << tool << ": error: " << option_error_message(e) << " (see " << tool << " --help)\n";
    Ranks::abort_all(2);
    return 2;
  } catch (const ParameterError& e) {
    const auto option = options.find(e.parameter());
    std::cerr << tool << ": error: " << (option != options.end() ? option->second + ": " : "")
              << e.what() << "\n";
    Ranks::abort_all(1);
    return 1;
  } catch (const std::exception& e) {
    std::cerr << tool << ": error: " << e.what() << "\n";
    Ranks::abort_all(1);
    return 1;
  }
}

bool parse(int argc, char** argv, const char* tool, const char* synopsis,
           po::options_description& options, po::positional_options_description* positional,
           po::variables_map& vm) {
  po::options_description generic("General options");
  generic.add_options()("help,h", "print this help and exit")("version",
                                                              "print the version and exit")(
      "config", po::value<std::string>(),
      "read further options from an INI-style file (key = value, same names as the long options)");
  po::options_description all;
  all.add(options).add(generic);
  po::command_line_parser parser(argc, argv);
  parser.options(all);
  if (positional) parser.positional(*positional);
  po::store(parser.run(), vm);
  if (vm.count("help")) {
    std::cout << "Usage: " << synopsis << "\n\n" << all << "\n";
    return false;
  }
  if (vm.count("version")) {
    std::cout << tool << " (rockjoint) " << RJ_VERSION << "\n";
    return false;
  }
  if (vm.count("config")) {
    const std::string path = vm["config"].as<std::string>();
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot open config file " + path);
    po::store(po::parse_config_file(in, options), vm);
  }
  po::notify(vm);
  return true;
}

double quantity(const po::variables_map& vm, const std::string& option, Dimension dim) {
  try {
    return parse_quantity(vm[option].as<std::string>(), dim);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("--" + option + ": " + e.what());
  }
}

void require_output_dir(const po::variables_map& vm, const char* option) {
  if (!vm.count(option)) return;
  const std::filesystem::path p(vm[option].as<std::string>());
  const std::filesystem::path dir = p.has_parent_path() ? p.parent_path() : ".";
  if (!std::filesystem::is_directory(dir))
    throw std::invalid_argument(std::string("--") + option + ": directory " + dir.string() +
                                " does not exist");
}

void info(const char* tool, const std::string& message) {
  std::cerr << tool << ": " << message << "\n";
}

} // namespace rj::cli
