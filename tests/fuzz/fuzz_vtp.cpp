// The VTK XML PolyData reader, under both its users: the model state (checkpoints, specimens)
// and the joint surface. A file reads or is refused with std::runtime_error. A state that loads
// saves and loads again to the same bytes (the format is lossless), and a surface that loads
// has finite vertices and triangles that index them.
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "check_mesh.hpp"
#include "fuzz_input.hpp"
#include "io/vtk_xml.hpp"
#include "state/model_state.hpp"
#include "surface/import.hpp"

namespace {

std::string bytes_of(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void check_state(const rj::vtk::PolyData& data, const std::filesystem::path& file) {
  rj::Model m;
  try {
    m = rj::model_from_polydata(data, file.string());
  } catch (const std::runtime_error&) {
    return;
  }
  const std::filesystem::path once = file.string() + ".once.vtp",
                              twice = file.string() + ".twice.vtp";
  rj::save_model(once, m);
  try {
    rj::save_model(twice, rj::load_model(once));
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    rj::fuzz::broken("a state that loaded does not load once saved");
  }
  const bool same = bytes_of(once) == bytes_of(twice);
  std::filesystem::remove(once);
  std::filesystem::remove(twice);
  if (!same) rj::fuzz::broken("a saved state does not round-trip");
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto file = rj::fuzz::as_file(data, size, ".vtp");
  try {
    check_state(rj::vtk::read_vtp(file), file);
  } catch (const std::runtime_error&) {
  }
  try {
    rj::fuzz::check_mesh(rj::load_surface(file));
  } catch (const std::runtime_error&) {
  }
  return 0;
}
