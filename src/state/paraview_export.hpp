#pragma once
// ParaView companions of a model state: the parts of a model that a state file keeps as field
// data (bonds, smooth joints, cracks, walls, the joint surface), each as its own VTK XML
// PolyData with geometry ParaView can draw and cell arrays named with their units. No VTK
// needed: the files are written with write_vtp.
//
// Typical use, for every frame of a test:
//   rj::save_model(dir / "frame_000400.vtp", model);               // the particles
//   rj::paraview::write_companions(dir / "frame_000400", model);   // frame_000400.bonds.vtp ...
//   frames.push_back({model.time, dir / "frame_000400"});
// and at the end of the run, one collection per part beside the frames:
//   rj::paraview::write_companion_collections(dir / "run", frames); // run.bonds.pvd ...
//
// What each part holds (one cell per item, in the model's order):
//   bonds    line cells between the two particle centres; points carry id, radius_m.
//            normal_force_N (tension +), shear_force_N (3), twist_moment_N_m,
//            bending_moment_N_m (3), tensile_strength_Pa, shear_strength_Pa,
//            broken_mode (UInt8: 0 intact, 1 tension, 2 shear)
//   joints   smooth joints as line cells between the two centres; points carry id, radius_m.
//            state (UInt8: 0 open, 1 sticking, 2 sliding, 3 bonded), normal (3),
//            normal_force_N (compression +), shear_force_N (3), dilation_m, bonded (UInt8),
//            broken_mode (UInt8), tensile_strength_Pa, shear_strength_Pa
//   cracks   one flat polygon (kCrackDiscSides sides) per crack: the disc of radius size_m
//            at the crack's position, across its normal. mode (UInt8: 1 tension, 2 shear),
//            size_m, normal (3), on_joint (UInt8), time_s, step (Int64),
//            particle_ids (Int64 x 2)
//   walls    one quad per wall (infinite planes as squares spanning the particles' extent).
//            normal (3), force_N (3), normal_stress_Pa (compression +), velocity_m_per_s (3),
//            finite (UInt8), contacts (Int64); field array wall_names (UInt8, one name per
//            line, in cell order)
//   surface  the joint surface's triangles (model coordinates). damage_per_m2 (cracks per
//            m2 of the triangle, see crack_counts), crack_count (Int64), area_m2
// A part with nothing in it (no bonds, no joint, ...) is an empty PolyData: every frame of a
// series has the same five files.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "io/vtk_xml.hpp"
#include "joint/damage.hpp"
#include "model/model.hpp"
#include "surface/mesh.hpp"

namespace rj::paraview {

constexpr int kCrackDiscSides = 16;

// The five parts, in the order of the file names below.
constexpr std::array<const char*, 5> kParts = {"bonds", "joints", "cracks", "walls", "surface"};

vtk::PolyData bonds_polydata(const Model& m);
vtk::PolyData joints_polydata(const Model& m);
vtk::PolyData cracks_polydata(const Model& m);
vtk::PolyData walls_polydata(const Model& m);
// damage_band_m as in crack_counts (<= 0: default_damage_band of the particles).
vtk::PolyData surface_polydata(const Model& m, double damage_band_m = 0.0);

// Writes <stem>.bonds.vtp, <stem>.joints.vtp, <stem>.cracks.vtp, <stem>.walls.vtp and
// <stem>.surface.vtp (each atomically) and returns their paths in that order. A stem ending
// in ".vtp" loses that extension first (so the state's own path can be passed). Throws
// std::runtime_error on I/O failure.
std::vector<std::filesystem::path> write_companions(const std::filesystem::path& stem,
                                                    const Model& m, double damage_band_m = 0.0);

// The path of one part: companion_path("out/f_0001", "bonds") is out/f_0001.bonds.vtp.
std::filesystem::path companion_path(const std::filesystem::path& stem, const std::string& part);

struct CompanionFrame {
  double time = 0.0;          // s
  std::filesystem::path stem; // as passed to write_companions
};
// One ParaView collection per part over a series of frames: <collection_stem>.bonds.pvd, ...
// (same order as kParts), their file entries relative to the collection's folder. Returns the
// paths written.
std::vector<std::filesystem::path>
write_companion_collections(const std::filesystem::path& collection_stem,
                            const std::vector<CompanionFrame>& frames);

} // namespace rj::paraview
