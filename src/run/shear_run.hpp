#pragma once
// Direct shear tests as run directories: the curve, the summary, ParaView frames, checkpoints
// to resume from, and series over several normal stresses. What rj-shear does, as a library.
//
// A run directory holds run.json (the options), curve.csv, summary.json, final.vtp (the state
// at the end), frames/frame_NNNN.vtp with frames.pvd, and while running checkpoint-STEP.vtp and
// checkpoint.json, which names it. A series directory holds run.json, one run directory per normal
// stress (named by it, e.g. 5MPa/) and series.csv.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "model/process_share.hpp"
#include "procedure/direct_shear.hpp"

namespace rj {

struct ShearRunOptions {
  std::filesystem::path specimen;      // a jointed box specimen state (rj-specimen --joint)
  std::vector<double> normal_stresses; // Pa; more than one makes a series
  DirectShear test;                    // its normal_stress is set from the list
  int frames = 0;                      // ParaView frames over the shear (plus the first)
  int64_t checkpoint_every = 0;        // steps between checkpoints; 0: none
  bool energy = false;                 // keep the energy budget (summary.json's "energy")
  double progress_seconds = 2.0;       // wall seconds between progress lines
};

using ShearLog = std::function<void(const std::string&)>;

struct ShearOutcome {
  bool finished = false;               // false: stopped early, resumable
  std::vector<ShearSummary> summaries; // of the finished runs, in the order of the stresses
  int interrupted_by = 0;              // the signal that stopped it (run/interrupt.hpp), or 0
  int64_t stopped_at_step = -1;        // the step of the checkpoint it left; 0 between runs
  bool finished_before = false;        // a resumed run that had finished already
};

// Runs the test or series into dir (created; refused when it holds a run already). With
// stop_after_steps > 0 it stops after that many steps, leaving a checkpoint (a batch job's
// time limit, or a test of resuming).
//
// Several processes (MPI ranks) may run one series together, on a folder they all see: each
// runs its share of the normal stresses (run k in process k mod count), and the files are
// those one process writes. stop_after_steps then counts each process's steps; the outcome's
// summaries and `finished` are the whole series', in every process.
ShearOutcome run_shear(const ShearRunOptions& options, const std::filesystem::path& dir,
                       const ShearLog& log = {}, int64_t stop_after_steps = 0,
                       const ProcessShare& share = {});

// Continues the run or series in dir from its checkpoints; finished runs are kept as they
// are. The results equal those of the uninterrupted run.
ShearOutcome resume_shear(const std::filesystem::path& dir, const ShearLog& log = {},
                          int64_t stop_after_steps = 0, const ProcessShare& share = {});

// The name of a series member's directory: the normal stress in MPa, e.g. "5MPa", "0.5MPa".
std::string normal_stress_dir_name(double sigma_n);

// The CSV header of curve.csv.
extern const char* const shear_curve_header;

} // namespace rj
