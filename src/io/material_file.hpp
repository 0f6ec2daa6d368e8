#pragma once
// Material files: every micro-property of a bonded rock and the genesis settings that go with
// it, in the INI syntax of Boost.ProgramOptions config files ("[bond]" then "modulus = 50GPa").
// Values are SI; unit suffixes are accepted (parse_quantity).
#include <filesystem>
#include <string>

#include "model/material.hpp"

namespace rj {

struct MaterialFile {
  Material material;
  double porosity = 0.36;        // genesis target porosity
  double isotropic_stress = 1e5; // Pa: locked-in isotropic stress of the genesis
  double bond_gap_ratio = 0.5;   // bonds join particles closer than this x rmin
};

// Reads and checks a material file. Throws std::runtime_error with one line naming the file
// and the unknown, missing, duplicate or invalid key.
MaterialFile read_material_file(const std::filesystem::path& path);
MaterialFile parse_material_text(const std::string& text, const std::string& what);

// The file's text, with comments stating units; round-trips through parse_material_text.
std::string material_file_text(const MaterialFile& m, const std::string& heading = {});

// Writes atomically.
void write_material_file(const std::filesystem::path& path, const MaterialFile& m,
                         const std::string& heading = {});

} // namespace rj
