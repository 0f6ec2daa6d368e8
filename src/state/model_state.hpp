#pragma once
// The whole model in one VTK XML PolyData file: particles as points (with vertex cells and
// their arrays, so ParaView shows them), everything else (walls, bonds, contact histories,
// cracks, loads, material, clock, neighbour-build record) as field data. Lossless: a loaded
// model continues bit for bit as the saved one would have.
#include <filesystem>

#include "io/vtk_xml.hpp"
#include "model/model.hpp"

namespace rj {

// Writes atomically. Throws std::runtime_error on I/O failure.
void save_model(const std::filesystem::path& path, const Model& m);

// Reads a state written by save_model. Throws std::runtime_error with one line naming the
// file and the problem (missing, truncated, corrupt, not a model state, inconsistent arrays).
Model load_model(const std::filesystem::path& path);

// The same through the in-memory PolyData, for tools that add arrays of their own.
vtk::PolyData model_to_polydata(const Model& m);
Model model_from_polydata(const vtk::PolyData& data, const std::string& what);

} // namespace rj
