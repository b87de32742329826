// Calibration: the paper's training step (§4, "we select a set of fragments
// as training data"), done by search instead of by hand. Given labelled
// fragments, it finds the parameters whose segmentations score best against
// the labels, one parameter at a time over a grid of candidates, repeated
// until a round changes nothing (coordinate descent). The same machinery
// runs the quality benchmark's sweeps and ablations.
#pragma once

#include "sherd/eval/eval.h"
#include "sherd/pipeline.h"

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace sherd {

/// A fragment with its true facets, as read from a labelled PLY or made by
/// make_fragment.
struct LabelledFragment {
  std::string name;
  std::string group;  ///< e.g. the difficulty level, for grouped means
  Mesh mesh;
  std::vector<std::int32_t> gt_facet;
  std::vector<std::uint8_t> gt_fracture;
};

/// A labelled PLY (vertex properties gt_facet, gt_fracture) as a fragment;
/// its group is the level of a `sherd synth` file name
/// (<object>_<level>_<k>.ply), else empty.
/// \throw InvalidInput when the labels are missing; what read_mesh throws.
[[nodiscard]] LabelledFragment read_labelled_fragment(const std::filesystem::path& path);

/// A labelled PLY, or every labelled PLY of a folder (sorted by name,
/// results `*.segmented.ply` left out).
[[nodiscard]] std::vector<LabelledFragment> read_labelled_fragments(const std::filesystem::path& path);

/// What calibration maximises over a set: mean fracture balanced accuracy
/// plus mean adjusted Rand index (telling fracture apart and segmenting
/// well count alike; ARI rather than RI, which rewards over-segmentation).
[[nodiscard]] double calibration_objective(std::span<const EvalScores> scores);

/// Runs the pipeline with `params` on every fragment (in parallel) and
/// scores each against its labels. Fragments are prepared per call; use
/// FragmentSet to prepare once for many calls.
class FragmentSet {
 public:
  explicit FragmentSet(std::vector<LabelledFragment> fragments);
  /// Scores of every fragment under `params`, in fragment order.
  [[nodiscard]] std::vector<EvalScores> score(const SegmentParams& params);
  [[nodiscard]] const std::vector<LabelledFragment>& fragments() const { return fragments_; }

 private:
  std::vector<LabelledFragment> fragments_;
  std::vector<PreparedScan> prepared_;
};

/// One parameter calibration may change, with its candidate values.
struct CalibrationAxis {
  std::string name;  ///< the params key (see for_each_param), or "roughness_threshold" / "fit_threshold"
  std::vector<double> candidates;
};

/// The axes `sherd calibrate` searches by default: ϖ (fixed, log-spaced), τ,
/// β, γ, ρ, ω.
[[nodiscard]] std::vector<CalibrationAxis> default_calibration_axes();

struct CalibrationStep {
  std::string axis;
  double value;
  double objective;
};

struct CalibrationResult {
  SegmentParams params;
  double objective = 0;
  double start_objective = 0;  ///< of the start parameters
  std::vector<CalibrationStep> tried;  ///< every evaluation, in order
};

/// Coordinate descent from `start` over `axes`, at most `rounds` rounds.
/// `progress` (may be empty) hears every evaluation.
[[nodiscard]] CalibrationResult calibrate(FragmentSet& set, const SegmentParams& start,
                                          std::span<const CalibrationAxis> axes, int rounds = 3,
                                          const std::function<void(const CalibrationStep&)>& progress = {});

/// Sets the parameter `name` (a params key or "roughness_threshold" / "fit_threshold") of
/// `params` to `value`.
/// \throw InvalidParams for an unknown name.
void set_param(SegmentParams& params, const std::string& name, double value);

}  // namespace sherd
